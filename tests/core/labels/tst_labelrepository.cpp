// SPDX-License-Identifier: GPL-3.0-or-later
// LabelRepository: the seeded EPIC-STATES schema, crops, labels with stable ids and history,
// the work-queue filters, progress counts and the EPIC-STATES import.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/io/epic.h"
#include "db/connection.h"
#include "db/labelrepository.h"
#include "db/migrations.h"
#include "db/project.h"

#include "testsupport.h"

using namespace hp;
using db::CropFilter;
using db::LabelRepository;
using db::ReviewStatus;

namespace {

db::StateCropRecord crop(const std::string& file, const std::string& category,
                         const std::string& track = {}, int index = 0)
{
    db::StateCropRecord c;
    c.file = file;
    c.category = category;
    c.participant = "P01";
    c.videoCode = "P01_01";
    c.frameNumber = 10 + index;
    c.split = "train";
    c.trackKey = track;
    c.sampleIndex = index;
    c.box = std::array<std::int64_t, 4>{1, 2, 30, 40};
    return c;
}

std::vector<std::string> states(const std::vector<db::StateSchemaEntry>& entries)
{
    std::vector<std::string> out;
    for (const auto& e : entries)
        out.push_back(e.state);
    return out;
}

} // namespace

class TestLabelRepository : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    int m_projects = 0;

    db::Project newProject()
    {
        return db::Project::create(
            test::path(m_dir, ("p" + std::to_string(m_projects++) + ".handprobe").c_str()));
    }

private Q_SLOTS:
    void schemaIsSeededFromEpicStates_data()
    {
        QTest::addColumn<QString>("category");
        QTest::addColumn<QString>("expected");
        QTest::newRow("drawer") << "drawer"
                                << "open,close,ambiguous";
        QTest::newRow("jar") << "jar"
                             << "open,close,inhand,outofhand,ambiguous";
        QTest::newRow("knife") << "knife"
                               << "inhand,outofhand,ambiguous";
        QTest::newRow("egg") << "egg"
                             << "inhand,outofhand,raw,cooked,ambiguous";
        QTest::newRow("carrot") << "carrot"
                                << "inhand,outofhand,raw,whole,cut,ambiguous";
        QTest::newRow("onion") << "onion"
                               << "inhand,outofhand,raw,cooked,whole,cut,peeled,unpeeled,ambiguous";
        QTest::newRow("microwave/oven") << "microwave/oven"
                                        << "open,close,ambiguous";
        QTest::newRow("unknown: every state")
            << "pan"
            << "open,close,inhand,outofhand,raw,cooked,whole,cut,peeled,unpeeled,ambiguous";
    }
    void schemaIsSeededFromEpicStates()
    {
        QFETCH(QString, category);
        QFETCH(QString, expected);
        db::Project p = newProject();
        LabelRepository repo(p.connection());
        const auto entries = repo.schemaFor(category.toStdString());
        QCOMPARE(QString::fromStdString(core::join(states(entries), ",")), expected);
        QCOMPARE(QString::fromStdString(entries.front().shortcut).size(), 1);
    }

    void editsTheSchema()
    {
        db::Project p = newProject();
        LabelRepository repo(p.connection());
        repo.putSchemaEntry({"pan", "inhand", "I", 2});
        repo.putSchemaEntry({"pan", "outofhand", "T", 3});
        QCOMPARE(repo.schemaFor("pan").size(), std::size_t(2));
        repo.putSchemaEntry({"pan", "inhand", "H", 5});
        QCOMPARE(repo.schemaFor("pan").back().shortcut, std::string("H"));
        repo.removeSchemaEntry("pan", "inhand");
        QCOMPARE(repo.schemaFor("pan").size(), std::size_t(1));
    }

    void storesCropsAndLabels()
    {
        db::Project p = newProject();
        LabelRepository repo(p.connection());
        auto c = crop("a_0.jpg", "jar", "a", 0);
        repo.addCrop(c);
        QVERIFY(c.id > 0);
        QVERIFY(*repo.crop(c.id) == c);
        QVERIFY(*repo.cropByFile("a_0.jpg") == c);
        QVERIFY_THROWS_EXCEPTION(db::Error, [&] {
            auto dup = crop("a_0.jpg", "jar");
            repo.addCrop(dup);
        }());

        db::StateLabelRecord l;
        l.cropId = c.id;
        l.states = "open,inhand";
        l.annotator = "alice";
        repo.insertLabel(l);
        QCOMPARE(l.uid.size(), std::size_t(32));
        QVERIFY(!l.labelledAt.empty());
        QVERIFY(*repo.label(l.id) == l);
        QVERIFY(*repo.labelByUid(l.uid) == l);

        const std::string before = repo.labelContent(l.id);
        l.states = "close,inhand";
        l.labelledAt = "2026-01-01T00:00:00.000Z";
        repo.updateLabel(l);
        QVERIFY(*repo.label(l.id) == l);
        QVERIFY(repo.hadVersion("label", l.uid, before));
        QVERIFY(!repo.hadVersion("label", l.uid, repo.labelContent(l.id)));

        // An undone deletion comes back with its id and uid.
        const db::StateLabelRecord kept = l;
        repo.deleteLabel(l.id);
        QVERIFY(!repo.label(l.id));
        QCOMPARE(p.connection().queryInt("SELECT deleted FROM annotation_history "
                                         "ORDER BY rowid DESC LIMIT 1"),
                 std::int64_t(1));
        db::StateLabelRecord again = kept;
        repo.insertLabel(again);
        QVERIFY(again == kept);
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, [&] {
            db::StateLabelRecord missing = kept;
            missing.id = 999;
            repo.updateLabel(missing);
        }());
    }

    void filtersTheQueue()
    {
        db::Project p = newProject();
        LabelRepository repo(p.connection());
        for (int k = 0; k < 6; ++k) {
            auto c = crop("t_" + std::to_string(k) + ".jpg", k < 4 ? "jar" : "drawer", "t", k);
            if (k == 5)
                c.split = "test";
            repo.addCrop(c);
            if (k % 2 == 0) {
                db::StateLabelRecord l;
                l.cropId = c.id;
                l.states = k < 4 ? "open" : "close";
                l.review = k == 2 ? ReviewStatus::Accepted : ReviewStatus::Pending;
                repo.insertLabel(l);
            }
        }
        const auto count = [&](CropFilter f) { return int(repo.queue(f).size()); };
        QCOMPARE(count({}), 6);
        QCOMPARE(count({.category = "jar"}), 4);
        QCOMPARE(count({.split = "test"}), 1);
        QCOMPARE(count({.labelled = CropFilter::Labelled::Yes}), 3);
        QCOMPARE(count({.category = "jar", .labelled = CropFilter::Labelled::No}), 2);
        QCOMPARE(count({.review = ReviewStatus::Pending}), 2);
        QCOMPARE(count({.review = ReviewStatus::Accepted}), 1);
        QCOMPARE(count({.trackKey = "t"}), 6);
        const auto rows = repo.queue({});
        QCOMPARE(rows[0].labelCount, 1);
        QCOMPARE(rows[1].labelCount, 0);
        QVERIFY(!rows[1].label);
        QCOMPARE(repo.trackCrops("t").size(), std::size_t(6));
        QCOMPARE(repo.distinctValues("category"), (std::vector<std::string>{"drawer", "jar"}));

        const auto progress = repo.progress();
        QCOMPARE(progress.at("jar").crops, std::int64_t(4));
        QCOMPARE(progress.at("jar").labelled, std::int64_t(2));
        QCOMPARE(progress.at("jar").accepted, std::int64_t(1));
        QCOMPARE(progress.at("jar").states.at("open"), std::int64_t(2));
        QCOMPARE(progress.at("drawer").states.at("close"), std::int64_t(1));
    }

    /// Rows of one file share a crop; a second import adds nothing; track keys come from
    /// the crop names.
    void importsEpicStatesRows()
    {
        db::Project p = newProject();
        LabelRepository repo(p.connection());
        std::vector<core::EpicStatesRow> rows = {
            {0, "jar", "open,inhand", "00000001_P01_01_1_9_0_0_3.jpg", "train", "P01", 2},
            {1, "drawer", "close", "00000002_P01_01_3_9_0_0_0.jpg", "train", "P01", 3},
            {2, "jar", "open", "00000001_P01_01_1_9_0_0_3.jpg", "train", "P01", 4}};
        const auto entryOf = [](const std::string& file) -> std::optional<db::EpicStatesCropEntry> {
            if (file.starts_with("00000002"))
                return std::nullopt;
            return db::EpicStatesCropEntry{"P01_01", 5, {10, 20, 110, 120}, R"({"frame": 5})"};
        };
        core::Feedback feedback;
        db::EpicStatesImportCounts n;
        db::writeTransaction(p.connection(),
                             [&] { n = repo.importEpicStates(rows, entryOf, feedback); });
        QCOMPARE(n.crops, std::int64_t(2));
        QCOMPARE(n.labels, std::int64_t(3));
        const auto jar = repo.cropByFile("00000001_P01_01_1_9_0_0_3.jpg");
        QCOMPARE(jar->trackKey, std::string("00000001_P01_01_1_9_0_0"));
        QCOMPARE(jar->sampleIndex, std::optional<std::int64_t>(3));
        QCOMPARE(jar->frameNumber, std::optional<std::int64_t>(5));
        QCOMPARE(jar->source, std::string(R"({"frame": 5})"));
        QCOMPARE(repo.labelsOf(jar->id).size(), std::size_t(2));
        QCOMPARE(repo.cropByFile("00000002_P01_01_3_9_0_0_0.jpg")->videoCode,
                 std::string("P01_01"));
        db::writeTransaction(p.connection(),
                             [&] { n = repo.importEpicStates(rows, entryOf, feedback); });
        QCOMPARE(n.present, std::int64_t(3));
        QCOMPARE(n.labels, std::int64_t(0));
        const auto all = repo.allLabels();
        QCOMPARE(all.size(), std::size_t(3));
        QCOMPARE(all[2].second.sourceRow, std::optional<std::int64_t>(2));
    }

    /// A project written before migration 0005 gets track keys and label uids.
    void migrationBackfillsOlderProjects()
    {
        const auto file = test::path(m_dir, "v4.handprobe");
        {
            db::Connection c = db::Connection::open(file, db::Connection::Mode::CreateNew);
            db::migrate(c, 4);
            c.exec("INSERT INTO meta(key, value) VALUES ('app', 'handprobe');"
                   "INSERT INTO state_crops(file, category) VALUES "
                   "('00000001_P01_01_1_9_0_-1_12.jpg', 'jar'), ('odd.jpg', 'jar');"
                   "INSERT INTO state_labels(crop_id, states) VALUES (1, 'open');");
        }
        db::Project p = db::Project::open(file);
        LabelRepository repo(p.connection());
        const auto c = repo.cropByFile("00000001_P01_01_1_9_0_-1_12.jpg");
        QCOMPARE(c->trackKey, std::string("00000001_P01_01_1_9_0_-1"));
        QCOMPARE(c->sampleIndex, std::optional<std::int64_t>(12));
        QCOMPARE(repo.cropByFile("odd.jpg")->trackKey, std::string());
        QCOMPARE(repo.labelsOf(c->id).front().uid.size(), std::size_t(32));
    }
};

QTEST_GUILESS_MAIN(TestLabelRepository)
#include "tst_labelrepository.moc"
