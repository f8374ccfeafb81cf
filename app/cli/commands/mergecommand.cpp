// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe merge OURS THEIRS`: brings the labels and ROI regions of another copy of a
// project into this one. Labels and regions are matched by uid; the version history that
// every copy keeps (annotation_history) tells an edit on one side from edits on both, so a
// one-sided edit is taken and a two-sided one is listed as a conflict, never overwritten
// silently (docs/annotation.md "Merging").
#include "app/cli/command.h"
#include "app/cli/consolefeedback.h"
#include "core/base/error.h"
#include "core/base/text.h"
#include "core/labels/statelabel.h"
#include "db/connection.h"
#include "db/labelrepository.h"
#include "db/project.h"
#include "db/roirepository.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

/// Counts of one kind of item (labels or regions).
struct MergeCounts {
    std::int64_t added = 0;
    std::int64_t updated = 0;   ///< theirs was newer: taken
    std::int64_t unchanged = 0; ///< identical, or ours was newer
    std::int64_t deletedHere = 0;
    std::int64_t conflicts = 0;
    json toJson() const
    {
        return {{"added", added},
                {"updated", updated},
                {"unchanged", unchanged},
                {"deleted_here", deletedHere},
                {"conflicts", conflicts}};
    }
};

/// How a uid's two versions relate, decided from each side's history.
enum class Relation { Same, OursNewer, TheirsNewer, Conflict };

class Merger {
public:
    Merger(db::Connection& ours, db::Connection& theirs, bool preferTheirs)
        : m_ours(ours)
        , m_theirs(theirs)
        , m_preferTheirs(preferTheirs)
    {
    }

    void run()
    {
        mergeSchema();
        mergeLabels();
        mergeFrames();
        mergeRegions();
        copyHistory();
    }

    json report() const
    {
        return {{"labels", m_labels.toJson()},     {"regions", m_regions.toJson()},
                {"crops_added", m_cropsAdded},     {"frames_added", m_framesAdded},
                {"schema_added", m_schemaAdded},   {"conflicts", m_conflicts},
                {"disagreements", m_disagreements}};
    }

private:
    Relation relate(std::string_view kind, std::string_view uid, const std::string& ours,
                    const std::string& theirs, db::LabelRepository& oursRepo,
                    db::LabelRepository& theirsRepo)
    {
        if (ours == theirs)
            return Relation::Same;
        if (oursRepo.hadVersion(kind, uid, theirs))
            return Relation::OursNewer;
        if (theirsRepo.hadVersion(kind, uid, ours))
            return Relation::TheirsNewer;
        return Relation::Conflict;
    }

    bool everSeen(std::string_view kind, std::string_view uid)
    {
        db::Statement st =
            m_ours.prepare("SELECT 1 FROM annotation_history WHERE kind = ? AND uid = ? LIMIT 1");
        st.bindAll(kind, uid);
        return st.step();
    }

    void conflict(std::string kind, const std::string& uid, const std::string& what,
                  const json& ours, const json& theirs)
    {
        m_conflicts.push_back({{"kind", std::move(kind)},
                               {"uid", uid},
                               {"item", what},
                               {"ours", ours},
                               {"theirs", theirs},
                               {"kept", m_preferTheirs ? "theirs" : "ours"}});
    }

    static json describe(const db::StateLabelRecord& l)
    {
        return l.states.empty() && l.annotator.empty()
                   ? json(nullptr)
                   : json{{"states", l.states},
                          {"annotator", l.annotator},
                          {"labelled_at", l.labelledAt},
                          {"review", db::reviewStatusName(l.review)}};
    }

    void mergeSchema()
    {
        db::LabelRepository ours(m_ours), theirs(m_theirs);
        const auto mine = ours.schema();
        for (const db::StateSchemaEntry& e : theirs.schema()) {
            const auto it = std::find_if(mine.begin(), mine.end(), [&](const auto& m) {
                return m.category == e.category && m.state == e.state;
            });
            if (it == mine.end()) {
                ours.putSchemaEntry(e);
                ++m_schemaAdded;
            } else if (!(*it == e)) {
                conflict("schema", e.category + "/" + e.state, e.category + " " + e.state,
                         {{"shortcut", it->shortcut}, {"position", it->position}},
                         {{"shortcut", e.shortcut}, {"position", e.position}});
                if (m_preferTheirs)
                    ours.putSchemaEntry(e);
            }
        }
    }

    std::int64_t ourCrop(const db::StateCropRecord& theirs, db::LabelRepository& ours)
    {
        if (const auto c = ours.cropByFile(theirs.file))
            return c->id;
        db::StateCropRecord copy = theirs;
        copy.id = 0;
        copy.segmentId.reset(); // segment ids are local to each project
        ++m_cropsAdded;
        return ours.addCrop(copy);
    }

    void mergeLabels()
    {
        db::LabelRepository ours(m_ours), theirs(m_theirs);
        for (const auto& [crop, label] : theirs.allLabels()) {
            const std::string theirsContent = theirs.labelContent(label.id);
            const auto mine = ours.labelByUid(label.uid);
            if (!mine) {
                if (ours.hadVersion("label", label.uid, theirsContent)) {
                    ++m_labels.deletedHere;
                    continue;
                }
                if (everSeen("label", label.uid)) {
                    conflict("label", label.uid, crop.file, nullptr, describe(label));
                    ++m_labels.conflicts;
                    if (!m_preferTheirs)
                        continue;
                }
                db::StateLabelRecord copy = label;
                copy.id = 0;
                copy.cropId = ourCrop(crop, ours);
                noteDisagreement(ours, copy, crop.file);
                ours.insertLabel(copy);
                ++m_labels.added;
                continue;
            }
            const Relation r = relate("label", label.uid, ours.labelContent(mine->id),
                                      theirsContent, ours, theirs);
            if (r == Relation::Same || r == Relation::OursNewer) {
                ++m_labels.unchanged;
                continue;
            }
            if (r == Relation::Conflict) {
                conflict("label", label.uid, crop.file, describe(*mine), describe(label));
                ++m_labels.conflicts;
                if (!m_preferTheirs)
                    continue;
            } else {
                ++m_labels.updated;
            }
            db::StateLabelRecord update = label;
            update.id = mine->id;
            update.cropId = mine->cropId;
            ours.updateLabel(update);
        }
    }

    /// Two annotators labelling one crop differently under different labels: both are kept
    /// (as the released CSV keeps both rows of its 21 duplicated files) and listed.
    void noteDisagreement(db::LabelRepository& ours, const db::StateLabelRecord& incoming,
                          const std::string& file)
    {
        for (const db::StateLabelRecord& l : ours.labelsOf(incoming.cropId))
            if (!l.states.empty() && !incoming.states.empty() &&
                !core::sameStateSet(l.states, incoming.states)) {
                m_disagreements.push_back(
                    {{"crop", file}, {"ours", describe(l)}, {"theirs", describe(incoming)}});
                return;
            }
    }

    void mergeFrames()
    {
        db::RoiRepository ours(m_ours), theirs(m_theirs);
        for (const db::RoiFrameRecord& f : theirs.frames()) {
            auto mine = ours.frameByName(f.name);
            if (!mine) {
                db::RoiFrameRecord copy = f;
                copy.id = 0;
                ours.ensureFrame(copy);
                mine = copy;
                ++m_framesAdded;
            }
            m_frameIds[f.id] = mine->id;
            if (ours.rasterLayerCount(mine->id) > 0)
                continue;
            db::Statement st =
                m_theirs.prepare("SELECT category, slack, png FROM roi_rasters WHERE frame_id = ?");
            st.bind(1, f.id);
            while (st.step()) {
                const auto png = st.columnBlob(2);
                ours.addRasterLayer(
                    mine->id, {st.columnText(0), int(st.columnInt(1))},
                    std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
            }
        }
    }

    void mergeRegions()
    {
        db::RoiRepository ours(m_ours), theirs(m_theirs);
        db::LabelRepository oursHistory(m_ours), theirsHistory(m_theirs);
        for (const db::RoiFrameRecord& f : theirs.frames())
            for (const db::RoiRegionRecord& region : theirs.regions(f.id)) {
                const std::string theirsContent = theirs.regionContent(region.id);
                const auto mine = ours.regionByUid(region.uid);
                const std::string what = core::str(f.name, " ", roiShapeName(region.region.shape));
                if (!mine) {
                    if (oursHistory.hadVersion("region", region.uid, theirsContent)) {
                        ++m_regions.deletedHere;
                        continue;
                    }
                    if (everSeen("region", region.uid)) {
                        conflict("region", region.uid, what, nullptr, theirsContent);
                        ++m_regions.conflicts;
                        if (!m_preferTheirs)
                            continue;
                    }
                    db::RoiRegionRecord copy = region;
                    copy.id = 0;
                    copy.frameId = m_frameIds.at(f.id);
                    ours.insertRegion(copy);
                    ++m_regions.added;
                    continue;
                }
                const std::string oursContent = ours.regionContent(mine->id);
                const Relation r = relate("region", region.uid, oursContent, theirsContent,
                                          oursHistory, theirsHistory);
                if (r == Relation::Same || r == Relation::OursNewer) {
                    ++m_regions.unchanged;
                    continue;
                }
                if (r == Relation::Conflict) {
                    conflict("region", region.uid, what, oursContent, theirsContent);
                    ++m_regions.conflicts;
                    if (!m_preferTheirs)
                        continue;
                } else {
                    ++m_regions.updated;
                }
                db::RoiRegionRecord update = region;
                update.id = mine->id;
                update.frameId = mine->frameId;
                ours.updateRegion(update);
            }
    }

    /// Their history joins ours, so a later merge with a third copy still sees which
    /// versions were superseded.
    void copyHistory()
    {
        db::Statement read =
            m_theirs.prepare("SELECT kind, uid, content, deleted, replaced_at FROM "
                             "annotation_history ORDER BY rowid");
        db::Statement insert = m_ours.prepare(
            "INSERT INTO annotation_history(kind, uid, content, deleted, replaced_at) "
            "SELECT ?1, ?2, ?3, ?4, ?5 WHERE NOT EXISTS (SELECT 1 FROM annotation_history "
            "WHERE kind = ?1 AND uid = ?2 AND content = ?3 AND deleted = ?4)");
        while (read.step())
            insert
                .bindAll(read.columnText(0), read.columnText(1), read.columnText(2),
                         read.columnInt(3), read.columnText(4))
                .run();
    }

    db::Connection& m_ours;
    db::Connection& m_theirs;
    bool m_preferTheirs;
    MergeCounts m_labels;
    MergeCounts m_regions;
    std::int64_t m_cropsAdded = 0;
    std::int64_t m_framesAdded = 0;
    std::int64_t m_schemaAdded = 0;
    std::map<std::int64_t, std::int64_t> m_frameIds;
    json m_conflicts = json::array();
    json m_disagreements = json::array();
};

void printCounts(std::ostream& out, const char* what, const json& c)
{
    out << "  " << what << ": " << c["added"] << " added, " << c["updated"] << " updated, "
        << c["unchanged"] << " unchanged, " << c["deleted_here"] << " deleted here, "
        << c["conflicts"] << " conflicts\n";
}

int merge(const Args& args, CommandContext& ctx)
{
    const auto& files = args.positionals();
    const std::string prefer = args.value("prefer");
    if (prefer != "ours" && prefer != "theirs")
        throw UsageError("--prefer: expected ours or theirs, got '" + prefer + "'");
    std::error_code ec;
    if (fs::equivalent(files[0], files[1], ec))
        throw UsageError("merge: " + files[0] + " and " + files[1] + " are the same project");
    db::Project ours = db::Project::open(files[0]);
    db::Project theirs = db::Project::open(files[1], true);
    json report;
    const auto work = [&] {
        Merger merger(ours.connection(), theirs.connection(), prefer == "theirs");
        merger.run();
        report = merger.report();
    };
    if (args.has("dry-run")) {
        db::Transaction tx(ours.connection()); // rolled back
        work();
    } else {
        db::writeTransaction(ours.connection(), work);
    }
    report["ours"] = files[0];
    report["theirs"] = files[1];
    report["dry_run"] = args.has("dry-run");
    if (ctx.json) {
        ctx.printJson(report);
        return 0;
    }
    ctx.out << (args.has("dry-run") ? "merge (dry run): " : "merge: ") << files[1] << " into "
            << files[0] << "\n";
    printCounts(ctx.out, "labels", report["labels"]);
    printCounts(ctx.out, "regions", report["regions"]);
    ctx.out << "  " << report["crops_added"] << " crops, " << report["frames_added"] << " frames, "
            << report["schema_added"] << " schema entries added\n";
    for (const json& c : report["conflicts"])
        ctx.out << "  conflict: " << c["kind"].get<std::string>() << " "
                << c["item"].get<std::string>() << " (uid " << c["uid"].get<std::string>()
                << "): ours " << c["ours"].dump() << ", theirs " << c["theirs"].dump() << "; kept "
                << c["kept"].get<std::string>() << "\n";
    for (const json& d : report["disagreements"])
        ctx.out << "  disagreement: crop " << d["crop"].get<std::string>() << ": ours "
                << d["ours"]["states"].get<std::string>() << ", theirs "
                << d["theirs"]["states"].get<std::string>() << " (both labels kept)\n";
    return 0;
}

const CommandRegistration mergeCommand{{
    "merge",
    "Merge the labels and ROI regions of another copy of a project into this one.",
    [] {
        return CommandLine("merge",
                           "Bring the state labels, label schema and ROI regions of THEIRS (a "
                           "copy of the same project another annotator worked on) into OURS, in "
                           "one transaction. Items are matched by their uid; an edit made on "
                           "one side only is taken, an item edited on both sides is a conflict: "
                           "listed, and resolved by --prefer (ours by default). Labels of one "
                           "crop that disagree are both kept and listed. THEIRS is not changed.")
            .positionals("OURS THEIRS", "The project to merge into, and the other copy.", 2, 2)
            .option("prefer", "ours|theirs", "Which side a conflict keeps.", "ours")
            .flag("dry-run", "Report what would change and change nothing.");
    },
    merge,
    true,
}};

} // namespace
} // namespace hp::app
