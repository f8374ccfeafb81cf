// SPDX-License-Identifier: GPL-3.0-or-later
// The job launcher: the catalog of typed job configs, validation, the command line it runs,
// the generated form (round trip, inline errors), presets in the project, clone/resume.
#include "core/base/files.h"
#include "db/project.h"
#include "widgets/launcher/jobschema.h"
#include "widgets/launcher/launcherdialog.h"
#include "widgets/launcher/launcherform.h"
#include "widgets/launcher/presetstore.h"

#include "testsupport.h"

#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QMap>
#include <QSpinBox>

using namespace hp::ui;

class TestLauncher : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void catalogCoversEveryJob()
    {
        QStringList kinds;
        for (const JobSchema& s : jobCatalog())
            kinds << s.kind;
        for (const char* k :
             {"mine", "train-states", "train-acp", "train-grasp", "embed", "infer-roi",
              "infer-grasp", "infer-affordance", "eval-roi", "eval-gao", "eval-states"})
            QVERIFY2(kinds.contains(QLatin1String(k)), k);
        QCOMPARE(kinds.count(QStringLiteral("train-states")), 5); // one per method
        for (const JobSchema& s : jobCatalog())
            for (const ConfigField& f : s.fields) {
                QVERIFY2(!f.tooltip.isEmpty(), qPrintable(s.kind + QLatin1Char('.') + f.key));
                if (f.defaultValue.isValid() && f.type != ConfigField::Type::Choice &&
                    f.type != ConfigField::Type::Boolean && f.type != ConfigField::Type::File &&
                    f.type != ConfigField::Type::Folder && f.type != ConfigField::Type::Text) {
                    const double d = f.defaultValue.toDouble();
                    QVERIFY2(d >= f.minimum && d <= f.maximum,
                             qPrintable(s.kind + QLatin1Char('.') + f.key));
                }
            }
    }

    void defaultsNeedOnlyTheRequiredPaths()
    {
        const JobSchema* acp = findJobSchema(QStringLiteral("train-acp"));
        QVERIFY(acp);
        QCOMPARE(validateConfig(*acp, defaultConfig(*acp)),
                 QStringList{QStringLiteral("out: required")});
        QJsonObject c = defaultConfig(*acp);
        c.insert(QStringLiteral("out"), QStringLiteral("acp.pt"));
        QVERIFY(validateConfig(*acp, c).isEmpty());
    }

    void validation_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QJsonValue>("value");
        QTest::addColumn<QString>("error");
        QTest::newRow("below the minimum")
            << "epochs" << QJsonValue(0) << "epochs: 0 is below the minimum 1";
        QTest::newRow("above the maximum")
            << "lr" << QJsonValue(3.0) << "lr: 3 is above the maximum 1";
        QTest::newRow("not a whole number")
            << "batch" << QJsonValue(2.5) << "batch: not a whole number";
        QTest::newRow("unknown choice") << "trunk" << QJsonValue(QStringLiteral("vgg"))
                                        << "trunk: 'vgg' is not one of resnet18, resnet50";
        QTest::newRow("flag given as text")
            << "resume" << QJsonValue(QStringLiteral("yes")) << "resume: not true or false";
        QTest::newRow("unknown setting")
            << "colour" << QJsonValue(1) << "colour: not a setting of train-states";
    }
    void validation()
    {
        QFETCH(QString, key);
        QFETCH(QJsonValue, value);
        QFETCH(QString, error);
        const JobSchema* s = findJobSchema(QStringLiteral("train-states"));
        QJsonObject c = defaultConfig(*s);
        c.insert(QStringLiteral("out"), QStringLiteral("x.pt"));
        c.insert(key, value);
        QCOMPARE(validateConfig(*s, c), QStringList{error});
    }

    void commandLine()
    {
        const JobSchema& tscOhc = jobCatalog()[2];
        QCOMPARE(tscOhc.title, QStringLiteral("Train states: TSC+OHC"));
        QJsonObject c = defaultConfig(tscOhc);
        c.insert(QStringLiteral("out"), QStringLiteral("run.pt"));
        c.insert(QStringLiteral("epochs"), 3);
        c.insert(QStringLiteral("resume"), true);
        const QStringList args = commandArguments(tscOhc, c, QStringLiteral("/p/demo.handprobe"));
        QCOMPARE(args.mid(0, 8), (QStringList{"train", "states", "--project", "/p/demo.handprobe",
                                              "--method", "tsc+ohc", "--out", "run.pt"}));
        QVERIFY(args.join(' ').contains(QStringLiteral("--epochs 3 ")));
        QVERIFY(args.join(' ').contains(QStringLiteral("--lr 0.0001 ")));
        QVERIFY(args.endsWith(QStringLiteral("--resume"))); // a true flag has no value
        c.insert(QStringLiteral("resume"), false);
        QVERIFY(!commandArguments(tscOhc, c, {}).contains(QStringLiteral("--resume")));
        QVERIFY(!commandArguments(tscOhc, c, {}).contains(QStringLiteral("--init"))); // unset
    }

    void formRoundTripAndErrors()
    {
        LauncherForm form(*findJobSchema(QStringLiteral("train-acp")));
        auto* epochs = qobject_cast<QSpinBox*>(form.editor(QStringLiteral("epochs")));
        auto* lr = qobject_cast<QLineEdit*>(form.editor(QStringLiteral("lr")));
        auto* backbone = qobject_cast<QComboBox*>(form.editor(QStringLiteral("backbone")));
        QVERIFY(epochs && lr && backbone);
        QCOMPARE(epochs->value(), 400);
        QCOMPARE(epochs->maximum(), 100000);
        QVERIFY(epochs->toolTip().contains(QStringLiteral("[1, 100000]")));
        QCOMPARE(form.errors(), QStringList{QStringLiteral("out: required")});
        QJsonObject c = defaultConfig(form.schema());
        c.insert(QStringLiteral("out"), QStringLiteral("acp.pt"));
        c.insert(QStringLiteral("backbone"), QStringLiteral("resnet18"));
        c.insert(QStringLiteral("no-hand-hiding"), true);
        c.insert(QStringLiteral("from-an-older-version"), 1); // ignored
        form.setConfig(c);
        c.remove(QStringLiteral("from-an-older-version"));
        QCOMPARE(form.config(), c);
        QVERIFY(form.errors().isEmpty());
        lr->setText(QStringLiteral("fast"));
        QCOMPARE(form.errors(), QStringList{QStringLiteral("lr: 'fast' is not a number")});
        lr->setText(QStringLiteral("1e-3"));
        QCOMPARE(form.config().value(QStringLiteral("lr")).toDouble(), 1e-3);
        // A job's stored config (as the command wrote it, jobs.config) spells keys with
        // underscores; Resume and Clone read it back into the same fields.
        form.setConfig({{"iters_per_epoch", 3}, {"max_frames", 60}, {"epochs", 2}});
        QCOMPARE(form.config().value(QStringLiteral("iters-per-epoch")).toInt(), 3);
        QCOMPARE(form.config().value(QStringLiteral("max-frames")).toInt(), 60);
        QCOMPARE(epochs->value(), 2);
    }

    /// Every field and project option of the catalog is an option of its command (as its
    /// --help lists it), so no launcher setting makes the job fail at its first word.
    void everyFieldIsAnOptionOfItsCommand()
    {
        QMap<QString, QString> helpOf;
        QStringList missing;
        for (const JobSchema& s : jobCatalog()) {
            const QString command = s.command.join(QLatin1Char(' '));
            if (!helpOf.contains(command)) {
                const auto r = hp::test::runHandprobe(QStringList(s.command) << "--help");
                QVERIFY2(r.exitCode == 0, qPrintable(command + QStringLiteral(": ") + r.err));
                helpOf.insert(command, r.out);
            }
            QStringList keys;
            for (const ConfigField& f : s.fields)
                keys << f.key;
            if (!s.projectOption.isEmpty())
                keys << s.projectOption;
            const QString& help = helpOf[command];
            for (const QString& key : keys) {
                const QString option = QStringLiteral("  --") + key;
                if (!help.contains(option + QLatin1Char(' ')) &&
                    !help.contains(option + QLatin1Char('\n')))
                    missing << s.kind + QStringLiteral(": --") + key;
            }
        }
        QVERIFY2(missing.isEmpty(), qPrintable(missing.join(QStringLiteral(", "))));
    }

    /// Resume continues the stopped run: train states switches its flag on; ACP and GUN-71
    /// name the run's .resume file, else its finished output, and refuse when neither exists.
    void resumeConfigNamesTheRunsFile()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("acp.pth"));
        const QString resumeFile = dir.filePath(QStringLiteral("acp.resume.pth"));
        const QJsonObject job{{"out", out}, {"epochs", 4}, {"iters_per_epoch", 2}};
        for (const char* kind : {"train-acp", "train-grasp"}) {
            const JobSchema* s = findJobSchema(QLatin1String(kind));
            QString problem;
            QVERIFY(!resumeConfig(*s, job, &problem));
            QVERIFY2(problem.contains(resumeFile) && problem.contains(QStringLiteral("Clone")),
                     qPrintable(problem));
            QVERIFY(!resumeConfig(*s, QJsonObject{{"epochs", 4}}, &problem));
            QVERIFY2(problem.contains(QStringLiteral("no output")), qPrintable(problem));
        }
        const JobSchema* acp = findJobSchema(QStringLiteral("train-acp"));
        QString problem;
        hp::core::writeFileAtomic(out.toStdString(), "finished");
        std::optional<QJsonObject> resumed = resumeConfig(*acp, job, &problem);
        QVERIFY(resumed);
        QCOMPARE(resumed->value(QStringLiteral("resume")).toString(), out);
        hp::core::writeFileAtomic(resumeFile.toStdString(), "stopped");
        resumed = resumeConfig(*acp, job, &problem);
        QVERIFY(resumed);
        QCOMPARE(resumed->value(QStringLiteral("resume")).toString(), resumeFile);
        QCOMPARE(resumed->value(QStringLiteral("epochs")).toInt(), 4); // the rest as it was

        resumed = resumeConfig(*findJobSchema(QStringLiteral("train-states")), job, &problem);
        QVERIFY(resumed);
        QCOMPARE(resumed->value(QStringLiteral("resume")).toBool(), true);
        QVERIFY(!resumeConfig(*findJobSchema(QStringLiteral("mine")), job, &problem));
        QVERIFY2(problem.contains(QStringLiteral("no resume setting")), qPrintable(problem));
    }

    void presetsAndClone()
    {
        QTemporaryDir dir;
        auto project =
            hp::db::Project::create((dir.path() + QStringLiteral("/p.handprobe")).toStdString());
        LauncherDialog dialog(&project.connection());
        QJsonObject c = defaultConfig(jobCatalog()[2]);
        c.insert(QStringLiteral("out"), QStringLiteral("tsc-ohc.pt"));
        c.insert(QStringLiteral("epochs"), 20);
        dialog.setJob(QStringLiteral("train-states"), c);
        QCOMPARE(dialog.kind(), QStringLiteral("train-states"));
        QCOMPARE(dialog.config().value(QStringLiteral("method")).toString(),
                 QStringLiteral("tsc+ohc"));
        QVERIFY(dialog.canStart());
        QVERIFY(dialog.savePreset(QStringLiteral("short run")));
        PresetStore store(project.connection());
        QCOMPARE(store.names(QStringLiteral("train-states")),
                 QStringList{QStringLiteral("short run")});
        QCOMPARE(store.load(QStringLiteral("train-states"), QStringLiteral("short run")),
                 dialog.config());
        // Replacing a preset keeps one row.
        c.insert(QStringLiteral("epochs"), 30);
        store.save(QStringLiteral("train-states"), QStringLiteral("short run"), c);
        QCOMPARE(store.names(QStringLiteral("train-states")).size(), 1);

        // A fresh dialog: defaults, cannot start without an output; the preset fills it.
        LauncherDialog second(&project.connection());
        second.setJob(QStringLiteral("train-states"), QJsonObject{{"method", "tsc"}});
        QVERIFY(!second.canStart());
        QVERIFY(second.loadPreset(QStringLiteral("short run")));
        QVERIFY(second.canStart());
        QCOMPARE(second.config().value(QStringLiteral("epochs")).toInt(), 30);
        QVERIFY(!second.loadPreset(QStringLiteral("no such preset")));
        store.remove(QStringLiteral("train-states"), QStringLiteral("short run"));
        QVERIFY(store.names(QStringLiteral("train-states")).isEmpty());
    }
};

QTEST_MAIN(TestLauncher)
#include "tst_launcher.moc"
