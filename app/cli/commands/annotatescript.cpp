// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe annotate-script`: scripted annotation through the GUI's own edit path (the undo
// commands of widgets/commands, each edit in its own transaction), printing "ack N" after
// every committed edit. Used to measure labelling throughput and by the SIGKILL test
// (tests/widgets/annotate/tst_annotatekill.cpp). docs/annotation.md lists the script lines.
#include "app/cli/command.h"
#include "app/cli/consolefeedback.h"
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/labels/statelabel.h"
#include "core/roi/roiediting.h"
#include "db/connection.h"
#include "db/labelrepository.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "widgets/commands/annotationstore.h"
#include "widgets/commands/labelcommands.h"
#include "widgets/commands/regioncommands.h"

#include <nlohmann/json.hpp>

#include <QUndoStack>

#include <chrono>
#include <memory>
#include <ostream>

namespace hp::app {
namespace {

core::Vec2 parsePoint(const std::string& token)
{
    const auto xy = core::split(token, ',');
    if (xy.size() != 2)
        throw core::InvalidArgument("point", "'" + core::printable(token) + "' is not x,y");
    return {core::parseDouble(xy[0], "x"), core::parseDouble(xy[1], "y")};
}

std::vector<core::Vec2> parsePoints(const std::vector<std::string>& words, std::size_t from)
{
    std::vector<core::Vec2> out;
    for (std::size_t k = from; k < words.size(); ++k)
        out.push_back(parsePoint(words[k]));
    return out;
}

int parseCategory(const std::string& word)
{
    const std::int64_t c = core::parseInt(word, "category");
    if (c < 0 || c > core::kRoiCategoryCount)
        throw core::InvalidArgument("category", word + " is not 0..4");
    return int(c);
}

class ScriptRunner {
public:
    ScriptRunner(db::Project& project, std::string annotator)
        : m_connection(project.connection())
        , m_store(m_connection)
        , m_labels(m_connection, std::move(annotator))
    {
        m_stack.setUndoLimit(0);
    }

    /// Runs one line; true when it made an edit.
    bool run(const std::vector<std::string>& w)
    {
        const std::string& op = w[0];
        const auto need = [&](std::size_t n) {
            if (w.size() < n)
                throw core::InvalidArgument(op, core::str("needs at least ", n - 1, " arguments"));
        };
        if (op == "annotator") {
            need(2);
            m_labels.setAnnotator(w[1]);
            return false;
        }
        if (op == "undo" || op == "redo") {
            if (op == "undo" ? !m_stack.canUndo() : !m_stack.canRedo())
                throw core::InvalidArgument(op, "nothing to " + op);
            op == "undo" ? m_stack.undo() : m_stack.redo();
            return checkWritten();
        }
        if (op == "key" || op == "label") {
            need(3);
            const std::int64_t crop = cropId(w[1]);
            const auto change =
                op == "key" ? m_labels.pressState(crop, w[2])
                            : m_labels.setStates(crop, w[2] == "-" ? std::vector<std::string>()
                                                                   : core::parseStateList(w[2]));
            if (!change)
                throw core::InvalidArgument(op, "'" + w[2] + "' does not apply to " + w[1]);
            return pushLabels({*change}, QStringLiteral("Label"));
        }
        if (op == "review") {
            need(3);
            const auto labels = db::LabelRepository(m_connection).labelsOf(cropId(w[1]));
            if (labels.empty())
                throw core::InvalidArgument(op, w[1] + " has no label to review");
            const db::ReviewStatus status = w[2] == "accept"   ? db::ReviewStatus::Accepted
                                            : w[2] == "reject" ? db::ReviewStatus::Rejected
                                                               : db::parseReviewStatus(w[2]);
            std::vector<std::string> comment(w.begin() + 3, w.end());
            return pushLabels(
                {*m_labels.review(labels.back().id, status, core::join(comment, " "))},
                QStringLiteral("Review"));
        }
        if (op == "frame") {
            need(4);
            db::RoiFrameRecord f{0,
                                 w[1],
                                 {},
                                 0,
                                 int(core::parseInt(w[2], "width")),
                                 int(core::parseInt(w[3], "height")),
                                 {},
                                 w.size() > 4 ? w[4] : std::string()};
            if (const auto parsed = core::parseRoiFrameName(w[1])) {
                f.videoCode = parsed->video;
                f.frameNumber = parsed->frame;
            }
            db::RoiRepository repo(m_connection);
            db::writeTransaction(m_connection, [&] { repo.ensureFrame(f); });
            m_frame = f.id;
            return false;
        }
        core::RoiRegion r;
        if (op == "polygon" || op == "polyline") {
            need(op == "polygon" ? 4 : 5);
            r.shape = op == "polygon" ? core::RoiShape::Polygon : core::RoiShape::Polyline;
            r.category = parseCategory(w[1]);
            r.action = w[2] == "-" ? std::string() : w[2];
            std::size_t at = 3;
            if (op == "polyline")
                r.width = core::parseDouble(w[at++], "width");
            r.points = parsePoints(w, at);
            return pushRegion({ui::regionedits::add(frame(), r)}, "Draw " + op);
        }
        if (op == "brush" || op == "erase") {
            need(4);
            r.shape = core::RoiShape::Brush;
            r.erase = op == "erase";
            r.category = parseCategory(w[1]);
            r.width = core::parseDouble(w[2], "width");
            r.points = parsePoints(w, 3);
            return pushRegion({ui::regionedits::add(frame(), r)}, "Paint");
        }
        if (op == "hand") {
            need(4);
            r.shape = core::RoiShape::Hand;
            r.category = core::kRoiNoCategory;
            r.points = parsePoints(w, 1);
            return pushRegion({ui::regionedits::add(frame(), r)}, "Draw hand");
        }
        if (op == "move" || op == "insert" || op == "delete-vertex" || op == "delete") {
            need(op == "delete" ? 2 : op == "delete-vertex" ? 3 : 4);
            const db::RoiRegionRecord before = regionAt(w[1]);
            if (op == "delete")
                return pushRegion({ui::regionedits::remove(before)}, "Delete region");
            const std::size_t vertex = std::size_t(core::parseInt(w[2], "vertex"));
            core::RoiRegion after = before.region;
            if (vertex >= after.points.size())
                throw core::InvalidArgument(
                    "vertex", core::str(vertex, " is not below ", after.points.size()));
            if (op == "move") {
                after.points[vertex] = parsePoint(w[3]);
            } else if (op == "insert") {
                after = core::insertVertex(after, vertex, parsePoint(w[3]));
            } else {
                const auto fewer = core::removeVertex(after, vertex);
                if (!fewer)
                    throw core::InvalidArgument("vertex", "the region would have too few points");
                after = *fewer;
            }
            return pushRegion({ui::regionedits::replace(before, after)}, "Edit region");
        }
        throw core::InvalidArgument(op, "unknown script command");
    }

private:
    std::int64_t cropId(const std::string& file)
    {
        const auto c = db::LabelRepository(m_connection).cropByFile(file);
        if (!c)
            throw core::InvalidArgument("crop", "no crop '" + core::printable(file) + "'");
        return c->id;
    }

    std::int64_t frame() const
    {
        if (!m_frame)
            throw core::InvalidArgument("region", "no frame selected (a `frame` line first)");
        return m_frame;
    }

    db::RoiRegionRecord regionAt(const std::string& word)
    {
        const auto regions = db::RoiRepository(m_connection).regions(frame());
        const std::int64_t k = core::parseInt(word, "region");
        if (k < 1 || k > std::int64_t(regions.size()))
            throw core::InvalidArgument("region", core::str(k, " is not 1..", regions.size()));
        return regions[std::size_t(k - 1)];
    }

    bool pushLabels(std::vector<ui::LabelChange> changes, const QString& text)
    {
        m_stack.push(new ui::LabelEditCommand(m_store, std::move(changes), text));
        return checkWritten();
    }

    bool pushRegion(std::vector<ui::RegionChange> changes, const std::string& text)
    {
        // Validate before pushing so a bad line never reaches the stack.
        for (const ui::RegionChange& c : changes)
            if (c.after)
                core::validateRoiRegion(c.after->region, "region");
        m_stack.push(
            new ui::RegionEditCommand(m_store, std::move(changes), QString::fromStdString(text)));
        return checkWritten();
    }

    /// True when the last push, undo or redo was written; throws its failure otherwise.
    bool checkWritten()
    {
        if (const QString failure = m_store.takeFailure(); !failure.isEmpty())
            throw core::Error(failure.toStdString());
        return true;
    }

    db::Connection& m_connection;
    ui::AnnotationStore m_store;
    ui::LabelEditor m_labels;
    QUndoStack m_stack;
    std::int64_t m_frame = 0;
};

int annotateScript(const Args& args, CommandContext& ctx)
{
    db::Project project = db::Project::open(args.value("project"));
    const std::string scriptPath = args.value("script");
    const std::string text = core::readFile(scriptPath, std::uint64_t(1) << 30);
    ScriptRunner runner(project, args.value("annotator"));
    const auto start = std::chrono::steady_clock::now();
    std::int64_t edits = 0, lineNumber = 0;
    for (const std::string& rawLine : core::split(text, '\n')) {
        ++lineNumber;
        ctx.feedback.throwIfCanceled();
        const std::string line(core::trim(rawLine));
        if (line.empty() || line[0] == '#')
            continue;
        std::vector<std::string> words;
        for (const std::string& w : core::split(line, ' '))
            if (!w.empty())
                words.push_back(w);
        try {
            if (runner.run(words)) {
                ++edits;
                ctx.out << "ack " << edits << "\n" << std::flush;
            }
        } catch (const core::CanceledError&) {
            throw;
        } catch (const std::exception& e) {
            throw core::FileError(scriptPath, core::str("line ", lineNumber, ": ", e.what()));
        }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double perMinute = seconds > 0 ? edits / seconds * 60 : 0;
    if (ctx.json)
        ctx.printJson({{"edits", edits}, {"seconds", seconds}, {"edits_per_minute", perMinute}});
    else
        ctx.err << "annotate-script: " << edits << " edits in " << core::formatDuration(seconds)
                << " (" << std::int64_t(perMinute) << " edits/min)\n";
    return 0;
}

const CommandRegistration annotateScriptCommand{{
    "annotate-script",
    "Run a scripted annotation session (labels, reviews, ROI regions, undo/redo).",
    [] {
        return CommandLine("annotate-script",
                           "Apply the edits of a script to a project exactly as the GUI does: "
                           "each edit is an undo command written in its own transaction, and "
                           "\"ack N\" is printed (and flushed) after the N-th edit is committed. "
                           "Lines: annotator NAME | key CROP STATE | label CROP STATES|- | "
                           "review CROP accept|reject|pending [COMMENT] | frame NAME W H [SPLIT] | "
                           "polygon CAT ACTION|- X,Y... | polyline CAT ACTION|- WIDTH X,Y... | "
                           "brush CAT WIDTH X,Y... | erase CAT WIDTH X,Y... | hand X,Y... | "
                           "move R V X,Y | insert R E X,Y | delete-vertex R V | delete R | undo | "
                           "redo (R: 1-based region of the current frame; # comments).")
            .required("project", "FILE.handprobe", "The project to edit.")
            .required("script", "FILE", "The script.")
            .option("annotator", "NAME", "Who the labels are recorded for.", "script");
    },
    annotateScript,
    true,
}};

} // namespace
} // namespace hp::app
