// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/playbackcontroller.h"

#include <algorithm>
#include <cmath>

namespace hp::ui {

PlaybackController::PlaybackController(QObject* parent)
    : QObject(parent)
{
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &PlaybackController::tick);
}

void PlaybackController::setVideo(qint64 frameCount, double fps, qint64 start)
{
    pause();
    m_frameCount = std::max<qint64>(frameCount, 0);
    m_fps = fps > 0 && std::isfinite(fps) ? fps : 30;
    m_position = -1;
    setPosition(m_frameCount ? std::clamp<qint64>(start, 0, m_frameCount - 1) : 0);
}

void PlaybackController::setPosition(qint64 frame)
{
    frame = m_frameCount ? std::clamp<qint64>(frame, 0, m_frameCount - 1) : 0;
    if (frame == m_position)
        return;
    m_position = frame;
    Q_EMIT positionChanged(frame);
}

void PlaybackController::seek(qint64 frame)
{
    setPosition(frame);
    restartClock();
}

void PlaybackController::step(qint64 delta)
{
    pause();
    setPosition(m_position + delta);
}

void PlaybackController::play()
{
    setRate(m_speed);
}

void PlaybackController::pause()
{
    setRate(0);
}

void PlaybackController::togglePlay()
{
    isPlaying() ? pause() : play();
}

void PlaybackController::setSpeed(double speed)
{
    speed = std::clamp(speed, kMinSpeed, kMaxSpeed);
    if (speed != m_speed) {
        m_speed = speed;
        Q_EMIT speedChanged(speed);
    }
    if (isPlaying())
        setRate(m_rate > 0 ? speed : -speed);
}

void PlaybackController::shuttleForward()
{
    if (m_rate > 0)
        setSpeed(std::min(m_speed * 2, kMaxSpeed));
    else
        setRate(m_speed);
}

void PlaybackController::shuttleBackward()
{
    if (m_rate < 0)
        setSpeed(std::min(m_speed * 2, kMaxSpeed));
    else
        setRate(-m_speed);
}

void PlaybackController::setRate(double rate)
{
    if (m_frameCount <= 1)
        rate = 0;
    // Starting at the end (forwards) or the start (backwards) replays from the other end.
    if (m_rate == 0 && rate > 0 && m_position >= m_frameCount - 1)
        setPosition(0);
    if (m_rate == 0 && rate < 0 && m_position <= 0)
        setPosition(m_frameCount - 1);
    const bool wasPlaying = isPlaying();
    const bool changed = rate != m_rate;
    m_rate = rate;
    restartClock();
    if (rate != 0) {
        // A tick per frame period, at most ~120 a second and at least 10.
        const double period = 1000.0 / (m_fps * std::abs(rate));
        m_timer.start(int(std::clamp(period, 8.0, 100.0)));
    } else {
        m_timer.stop();
    }
    if (changed)
        Q_EMIT rateChanged(rate);
    if (wasPlaying != isPlaying())
        Q_EMIT playingChanged(isPlaying());
}

void PlaybackController::restartClock()
{
    m_anchorFrame = m_position;
    m_clock.start();
}

void PlaybackController::tick()
{
    const double elapsed = double(m_clock.nsecsElapsed()) / 1e9;
    const qint64 target = m_anchorFrame + qint64(std::floor(elapsed * m_fps * m_rate));
    if ((m_rate > 0 && target >= m_frameCount - 1) || (m_rate < 0 && target <= 0)) {
        setPosition(target);
        pause(); // stop at the end of the travel
        return;
    }
    setPosition(target);
}

} // namespace hp::ui
