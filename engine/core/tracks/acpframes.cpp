// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/acpframes.h"

namespace hp::core {

std::vector<AcpFrame> acpFrames(std::span<const FrameDetections> frames, bool contactOnly)
{
    std::vector<AcpFrame> out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const FrameDetections& frame = frames[i];
        if (frame.hands.empty())
            continue;
        const HandDetection* best[2] = {nullptr, nullptr};
        for (const HandDetection& hand : frame.hands) {
            const bool contact = hand.state == HandState::PortableObject ||
                                 hand.state == HandState::StationaryObject;
            if ((contactOnly && !contact) || !(hand.score > 0))
                continue;
            const HandDetection*& slot = best[hand.side == HandSide::Left ? 0 : 1];
            if (!slot || hand.score > slot->score)
                slot = &hand;
        }
        AcpFrame f;
        f.frame = int(i);
        if (best[0])
            f.leftHand = best[0]->box;
        if (best[1])
            f.rightHand = best[1]->box;
        if (best[0] || best[1]) {
            for (const ObjectDetection& object : frame.objects) {
                if (object.score < 0)
                    continue;
                f.objects.push_back(object.box);
                f.objectScores.push_back(object.score);
            }
        }
        out.push_back(std::move(f));
    }
    return out;
}

} // namespace hp::core
