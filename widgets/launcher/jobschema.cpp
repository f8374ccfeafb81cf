// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/launcher/jobschema.h"

#include "ml/acp/acpcheckpoint.h"

#include <QCoreApplication>
#include <QFileInfo>

#include <cmath>

namespace hp::ui {
namespace {

/// A job with no settings yet (the catalog fills `fields` after).
JobSchema schema(QString kind, QString title, QStringList command,
                 QString projectOption = QStringLiteral("project"))
{
    JobSchema s;
    s.kind = std::move(kind);
    s.title = std::move(title);
    s.command = std::move(command);
    s.projectOption = std::move(projectOption);
    return s;
}

using Type = ConfigField::Type;

ConfigField integer(QString key, QString label, int value, int lo, int hi, QString tip)
{
    return {std::move(key), std::move(label), Type::Integer, value, double(lo), double(hi), {},
            std::move(tip)};
}
ConfigField real(QString key, QString label, double value, double lo, double hi, QString tip)
{
    return {std::move(key), std::move(label), Type::Real, value, lo, hi, {}, std::move(tip)};
}
ConfigField flag(QString key, QString label, QString tip)
{
    return {std::move(key), std::move(label), Type::Boolean, false, 0, 0, {}, std::move(tip)};
}
ConfigField choice(QString key, QString label, QStringList choices, QString tip)
{
    const QString first = choices.value(0);
    return {std::move(key),     std::move(label), Type::Choice, first, 0, 0,
            std::move(choices), std::move(tip)};
}
ConfigField path(QString key, QString label, Type type, bool required, QString tip)
{
    ConfigField f{std::move(key), std::move(label), type, {}, 0, 0, {}, std::move(tip)};
    f.required = required;
    return f;
}

ConfigField device()
{
    ConfigField f =
        choice(QStringLiteral("device"), QStringLiteral("Device"),
               {QStringLiteral("cpu"), QStringLiteral("cuda")}, QStringLiteral("Where to run."));
    return f;
}
ConfigField valSubject()
{
    ConfigField f =
        path(QStringLiteral("val-subject"), QStringLiteral("Validation subject"), Type::Text, false,
             QStringLiteral("GUN-71 subject held out for validation."));
    f.defaultValue = QStringLiteral("S7");
    return f;
}
ConfigField threads()
{
    return integer(QStringLiteral("threads"), QStringLiteral("Threads"), 0, 0, 256,
                   QStringLiteral("LibTorch threads (0: all cores)."));
}
ConfigField out(QString tip, Type type = Type::File)
{
    return path(QStringLiteral("out"), QStringLiteral("Output"), type, true, std::move(tip));
}

JobSchema trainStates(const QString& method, const QString& title)
{
    JobSchema s = schema(QStringLiteral("train-states"), title,
                         {QStringLiteral("train"), QStringLiteral("states")});
    ConfigField m =
        choice(QStringLiteral("method"), QStringLiteral("Method"),
               {QStringLiteral("tsc"), QStringLiteral("tsc+ohc"), QStringLiteral("simclr"),
                QStringLiteral("tcn"), QStringLiteral("simclr+tcn")},
               QStringLiteral("The pretraining method (reference.md §3)."));
    m.defaultValue = method;
    m.required = true;
    s.fields = {
        m,
        out(QStringLiteral("The final checkpoint file.")),
        integer(QStringLiteral("epochs"), QStringLiteral("Epochs"), 200, 1, 100000,
                QStringLiteral("Epochs (reference: 200).")),
        integer(QStringLiteral("batch"), QStringLiteral("Batch size"), 256, 2, 8192,
                QStringLiteral("Batch size (reference: 256).")),
        integer(QStringLiteral("image-size"), QStringLiteral("Image size"), 128, 32, 1024,
                QStringLiteral("Input size of the network in pixels (reference: 128).")),
        real(QStringLiteral("lr"), QStringLiteral("Learning rate"), 1e-4, 1e-8, 1,
             QStringLiteral("Adam learning rate.")),
        integer(QStringLiteral("seed"), QStringLiteral("Seed"), 0, 0, 1 << 30,
                QStringLiteral("Seed of the initialisation, sampling and augmentation.")),
        device(),
        threads(),
        integer(QStringLiteral("workers"), QStringLiteral("Loader threads"), 1, 0, 64,
                QStringLiteral("Loader threads building batches ahead of the step.")),
        path(QStringLiteral("init"), QStringLiteral("Initial weights"), Type::File, false,
             QStringLiteral("A torchvision ResNet state dict (torch.save) for every trunk; "
                            "default: random init.")),
        choice(QStringLiteral("trunk"), QStringLiteral("Trunk"),
               {QStringLiteral("resnet18"), QStringLiteral("resnet50")},
               QStringLiteral("The trunk architecture.")),
        integer(QStringLiteral("max-batches"), QStringLiteral("Batches per epoch"), 0, 0, 1 << 20,
                QStringLiteral("An epoch ends after this many batches (0: the method's 512, TCN "
                               "1024).")),
        integer(QStringLiteral("checkpoint-every"), QStringLiteral("Checkpoint every"), 0, 0,
                100000, QStringLiteral("Epochs between validation and checkpoint (0: 10, TCN 1).")),
        integer(QStringLiteral("keep-every"), QStringLiteral("Keep snapshot every"), 50, 0, 100000,
                QStringLiteral("Epochs between kept snapshots (0: none).")),
        flag(QStringLiteral("resume"), QStringLiteral("Resume"),
             QStringLiteral("Continue from the newest readable checkpoint of the output.")),
    };
    return s;
}

QVector<JobSchema> buildCatalog()
{
    QVector<JobSchema> c;
    c.push_back(
        schema(QStringLiteral("mine"), QStringLiteral("Mine tracks"), {QStringLiteral("mine")}));
    c.back().fields = {
        choice(QStringLiteral("kind"), QStringLiteral("Tracks"),
               {QStringLiteral("all"), QStringLiteral("objects"), QStringLiteral("hands"),
                QStringLiteral("acp-frames")},
               QStringLiteral("Which tracks to mine.")),
        flag(QStringLiteral("fix-quirks"), QStringLiteral("Fix reference quirks"),
             QStringLiteral("Repair the reference implementation's known quirks.")),
        flag(QStringLiteral("no-crops"), QStringLiteral("No crop strips"),
             QStringLiteral("Do not render crop strips (no video decoding).")),
        flag(QStringLiteral("keep-going"), QStringLiteral("Keep going"),
             QStringLiteral("After a video fails, mine the others (default: stop there).")),
        integer(QStringLiteral("threads"), QStringLiteral("Threads"), 0, 0, 64,
                QStringLiteral("Videos mined at once; 0: one per core (at most 8).")),
    };
    for (const auto& [method, title] :
         {std::pair{"tsc", "Train states: TSC"}, std::pair{"tsc+ohc", "Train states: TSC+OHC"},
          std::pair{"simclr", "Train states: SimCLR"}, std::pair{"tcn", "Train states: TCN"},
          std::pair{"simclr+tcn", "Train states: SimCLR+TCN"}})
        c.push_back(trainStates(QString::fromLatin1(method), QString::fromLatin1(title)));

    c.push_back(schema(QStringLiteral("train-acp"), QStringLiteral("Train ACP"),
                       {QStringLiteral("train"), QStringLiteral("acp")}));
    c.back().fields = {
        out(QStringLiteral("Final checkpoint; snapshots are written beside it.")),
        integer(QStringLiteral("epochs"), QStringLiteral("Epochs"), 400, 1, 100000,
                QStringLiteral("Epochs.")),
        integer(QStringLiteral("iters-per-epoch"), QStringLiteral("Steps per epoch"), 256, 1,
                1 << 20, QStringLiteral("Optimiser steps per epoch.")),
        integer(QStringLiteral("batch"), QStringLiteral("Batch size"), 64, 1, 4096,
                QStringLiteral("Patches per step.")),
        real(QStringLiteral("lr"), QStringLiteral("Learning rate"), 1e-4, 1e-8, 1,
             QStringLiteral("Adam learning rate (weight decay 1e-4).")),
        integer(QStringLiteral("seed"), QStringLiteral("Seed"), 0, 0, 1 << 30,
                QStringLiteral("Seed of sampling and initialisation.")),
        device(),
        threads(),
        choice(QStringLiteral("backbone"), QStringLiteral("Backbone"),
               {QStringLiteral("resnet50"), QStringLiteral("resnet18")},
               QStringLiteral("resnet50 (the paper) or resnet18.")),
        path(QStringLiteral("init"), QStringLiteral("Initial weights"), Type::File, false,
             QStringLiteral("torchvision ResNet state dict for the encoder.")),
        path(QStringLiteral("grasp-model"), QStringLiteral("Grasp model"), Type::File, false,
             QStringLiteral("GUN-71 checkpoint for grasp labels.")),
        flag(QStringLiteral("no-hand-hiding"), QStringLiteral("No hand hiding"),
             QStringLiteral("Ablation: do not hide the square in the input.")),
        flag(QStringLiteral("symmetric-context"), QStringLiteral("Symmetric context"),
             QStringLiteral("Ablation: the square in the centre of its context.")),
        flag(QStringLiteral("no-contact-filter"), QStringLiteral("No contact filter"),
             QStringLiteral("Ablation: frames with hands in any state.")),
        flag(QStringLiteral("no-object"), QStringLiteral("No object patches"),
             QStringLiteral("Ablation: no object patches, objects not in the target.")),
        flag(QStringLiteral("no-hand"), QStringLiteral("No hand patches"),
             QStringLiteral("Ablation: object patches only, hands not in the target.")),
        integer(QStringLiteral("checkpoint-every"), QStringLiteral("Snapshot every"), 25, 0, 100000,
                QStringLiteral("Epochs between snapshots (0: none).")),
        integer(QStringLiteral("validation-every"), QStringLiteral("Validate every"), 5, 1, 100000,
                QStringLiteral("Epochs between validation losses.")),
        integer(QStringLiteral("validation-items"), QStringLiteral("Validation patches"), 10000, 1,
                1 << 30, QStringLiteral("Validation patches drawn.")),
        real(QStringLiteral("val-fraction"), QStringLiteral("Validation fraction"), 0.05, 0, 0.9,
             QStringLiteral("Fraction of videos held out for validation.")),
        integer(QStringLiteral("max-frames"), QStringLiteral("Frames in memory"), 20000, 1,
                10000000, QStringLiteral("Frames kept in memory at most (evenly spread).")),
        path(QStringLiteral("resume"), QStringLiteral("Resume from"), Type::File, false,
             QStringLiteral("Continue a run from its output or .resume file.")),
    };

    c.push_back(schema(QStringLiteral("train-grasp"), QStringLiteral("Train grasp classifier"),
                       {QStringLiteral("train"), QStringLiteral("grasp")},
                       QStringLiteral("hand-tracks")));
    c.back().fields = {
        path(QStringLiteral("gun71"), QStringLiteral("GUN-71 crops"), Type::Folder, true,
             QStringLiteral("GUN-71 crops: a CSV (file,grasp,subject) or G01..G73 folders.")),
        out(QStringLiteral("Final checkpoint; snapshots are written beside it.")),
        integer(QStringLiteral("epochs"), QStringLiteral("Epochs"), 60, 1, 100000,
                QStringLiteral("Epochs.")),
        integer(QStringLiteral("batches-per-epoch"), QStringLiteral("Steps per epoch"), 64, 1,
                1 << 20, QStringLiteral("Steps per epoch.")),
        integer(QStringLiteral("batch"), QStringLiteral("Batch size"), 128, 1, 4096,
                QStringLiteral("Images (and track pairs) per step.")),
        real(QStringLiteral("lr"), QStringLiteral("Learning rate"), 1e-4, 1e-8, 1,
             QStringLiteral("Adam learning rate (weight decay 0.05).")),
        integer(QStringLiteral("seed"), QStringLiteral("Seed"), 0, 0, 1 << 30,
                QStringLiteral("Seed.")),
        device(),
        threads(),
        path(QStringLiteral("init"), QStringLiteral("Initial weights"), Type::File, false,
             QStringLiteral("torchvision ResNet-18 state dict for the trunk.")),
        valSubject(),
        integer(QStringLiteral("patience"), QStringLiteral("Patience"), 20, 1, 100000,
                QStringLiteral("Stop after this many epochs without a better validation mAP.")),
        flag(QStringLiteral("no-adaptation"), QStringLiteral("No adaptation loss"),
             QStringLiteral("Ablation: no L_t (ACP without L_t in the paper).")),
        integer(QStringLiteral("snapshot-every"), QStringLiteral("Snapshot every"), 3, 0, 100000,
                QStringLiteral("Epochs between snapshots (0: none).")),
        path(QStringLiteral("resume"), QStringLiteral("Resume from"), Type::File, false,
             QStringLiteral("Continue a run from its output or .resume file.")),
    };

    c.push_back(
        schema(QStringLiteral("embed"), QStringLiteral("Embed crops"), {QStringLiteral("embed")}));
    c.back().fields = {
        path(QStringLiteral("checkpoint"), QStringLiteral("Checkpoint"), Type::File, true,
             QStringLiteral("A `train states` checkpoint.")),
        out(QStringLiteral("The embeddings file (.npy).")),
        choice(QStringLiteral("network"), QStringLiteral("Network"),
               {QStringLiteral("object"), QStringLiteral("hand")},
               QStringLiteral("TSC+OHC: the object network or the hand network.")),
        integer(QStringLiteral("batch"), QStringLiteral("Batch size"), 64, 1, 4096,
                QStringLiteral("Crops per forward pass.")),
        device(),
        threads(),
    };

    for (const auto& [what, title] :
         {std::pair{"roi", "Infer ROI heatmaps"}, std::pair{"grasp", "Infer grasp heatmaps"},
          std::pair{"affordance", "Infer affordance heatmaps"}}) {
        c.push_back(schema(QStringLiteral("infer-") + QLatin1String(what),
                           QString::fromLatin1(title),
                           {QStringLiteral("infer"), QString::fromLatin1(what)}));
        c.back().fields = {
            path(QStringLiteral("checkpoint"), QStringLiteral("Checkpoint"), Type::File, true,
                 QStringLiteral("ACP checkpoint from `train acp`.")),
            path(QStringLiteral("video"), QStringLiteral("Video code"), Type::Text, true,
                 QStringLiteral("Video code in the project.")),
            path(QStringLiteral("frames"), QStringLiteral("Frames"), Type::Text, true,
                 QStringLiteral("0-based frame indices: 12,40-60,100-200:10.")),
            out(QStringLiteral("Output folder."), Type::Folder),
            device(),
            integer(QStringLiteral("batch"), QStringLiteral("Batch size"), 0, 0, 4096,
                    QStringLiteral("Patches per network call (0: by device).")),
            threads(),
        };
    }

    c.push_back(schema(QStringLiteral("eval-roi"), QStringLiteral("Evaluate EPIC-ROI"),
                       {QStringLiteral("eval"), QStringLiteral("roi")}));
    c.back().fields = {
        path(QStringLiteral("gt"), QStringLiteral("Ground truth"), Type::Folder, true,
             QStringLiteral("The EPIC-ROI data folder.")),
        path(QStringLiteral("frames"), QStringLiteral("Frame lists"), Type::File, true,
             QStringLiteral("annotated_frames.json (the split lists).")),
        path(QStringLiteral("pred"), QStringLiteral("Predictions"), Type::Folder, true,
             QStringLiteral("Predictions final_<frame>.png, 8-bit greyscale, any size.")),
        choice(QStringLiteral("split"), QStringLiteral("Split"),
               {QStringLiteral("val"), QStringLiteral("test")},
               QStringLiteral("Which frames to evaluate.")),
    };
    c.push_back(schema(QStringLiteral("eval-gao"), QStringLiteral("Evaluate GAO"),
                       {QStringLiteral("eval"), QStringLiteral("gao")}));
    c.back().fields = {
        path(QStringLiteral("dataset"), QStringLiteral("GAO dataset"), Type::Folder, true,
             QStringLiteral("The GAO folder: annotated_frames.json and val/, test/.")),
        path(QStringLiteral("pred"), QStringLiteral("Predictions"), Type::Folder, true,
             QStringLiteral("Grasp maps final_<frame>.npy (H x W x 33).")),
        choice(QStringLiteral("split"), QStringLiteral("Split"),
               {QStringLiteral("val"), QStringLiteral("test")},
               QStringLiteral("Which frames to evaluate.")),
    };
    c.push_back(schema(QStringLiteral("eval-states"), QStringLiteral("Evaluate EPIC-STATES"),
                       {QStringLiteral("eval"), QStringLiteral("states")}));
    c.back().fields = {
        path(QStringLiteral("checkpoint"), QStringLiteral("Checkpoint"), Type::File, true,
             QStringLiteral("Linear probe on this trunk (a `train states` checkpoint).")),
        choice(QStringLiteral("setting"), QStringLiteral("Setting"),
               {QStringLiteral("all"), QStringLiteral("novel")},
               QStringLiteral("Objects to train and evaluate on.")),
        choice(QStringLiteral("percent"), QStringLiteral("Training data"),
               {QStringLiteral("100"), QStringLiteral("12.5")},
               QStringLiteral("Training data per class in percent.")),
        integer(QStringLiteral("runs"), QStringLiteral("Runs"), 5, 1, 100,
                QStringLiteral("Linear-probe seeds 0..N-1, averaged.")),
        integer(QStringLiteral("probe-epochs"), QStringLiteral("Probe epochs"), 25, 1, 10000,
                QStringLiteral("Epochs per run (reference: 25).")),
        device(),
        threads(),
    };
    return c;
}

QString typeError(const ConfigField& f, const QJsonValue& v)
{
    switch (f.type) {
    case Type::Integer:
        if (!v.isDouble() || std::floor(v.toDouble()) != v.toDouble())
            return QCoreApplication::translate("JobSchema", "%1: not a whole number").arg(f.key);
        break;
    case Type::Real:
        if (!v.isDouble() || !std::isfinite(v.toDouble()))
            return QCoreApplication::translate("JobSchema", "%1: not a number").arg(f.key);
        break;
    case Type::Boolean:
        if (!v.isBool())
            return QCoreApplication::translate("JobSchema", "%1: not true or false").arg(f.key);
        break;
    default:
        if (!v.isString())
            return QCoreApplication::translate("JobSchema", "%1: not text").arg(f.key);
    }
    return {};
}

} // namespace

const ConfigField* JobSchema::field(const QString& key) const
{
    for (const ConfigField& f : fields)
        if (f.key == key)
            return &f;
    return nullptr;
}

const QVector<JobSchema>& jobCatalog()
{
    static const QVector<JobSchema> catalog = buildCatalog();
    return catalog;
}

const JobSchema* findJobSchema(const QString& kind)
{
    for (const JobSchema& s : jobCatalog())
        if (s.kind == kind)
            return &s;
    return nullptr;
}

QJsonObject defaultConfig(const JobSchema& schema)
{
    QJsonObject config;
    for (const ConfigField& f : schema.fields)
        if (f.defaultValue.isValid())
            config.insert(f.key, QJsonValue::fromVariant(f.defaultValue));
    return config;
}

QStringList validateConfig(const JobSchema& schema, const QJsonObject& config)
{
    const auto tr = [](const char* text) { return QCoreApplication::translate("JobSchema", text); };
    QStringList errors;
    for (auto it = config.begin(); it != config.end(); ++it)
        if (!schema.field(it.key()))
            errors << tr("%1: not a setting of %2").arg(it.key(), schema.kind);
    for (const ConfigField& f : schema.fields) {
        const QJsonValue v = config.value(f.key);
        const bool empty =
            v.isUndefined() || v.isNull() || (v.isString() && v.toString().isEmpty());
        if (empty) {
            if (f.required)
                errors << tr("%1: required").arg(f.key);
            continue;
        }
        if (const QString e = typeError(f, v); !e.isEmpty()) {
            errors << e;
            continue;
        }
        if (f.type == Type::Integer || f.type == Type::Real) {
            const double x = v.toDouble();
            if (x < f.minimum)
                errors << tr("%1: %2 is below the minimum %3").arg(f.key).arg(x).arg(f.minimum);
            else if (x > f.maximum)
                errors << tr("%1: %2 is above the maximum %3").arg(f.key).arg(x).arg(f.maximum);
        } else if (f.type == Type::Choice && !f.choices.contains(v.toString())) {
            errors << tr("%1: '%2' is not one of %3")
                          .arg(f.key, v.toString(), f.choices.join(QStringLiteral(", ")));
        }
    }
    return errors;
}

QStringList commandArguments(const JobSchema& schema, const QJsonObject& config,
                             const QString& projectFile)
{
    QStringList args = schema.command;
    if (!schema.projectOption.isEmpty() && !projectFile.isEmpty())
        args << QStringLiteral("--") + schema.projectOption << projectFile;
    for (const ConfigField& f : schema.fields) {
        const QJsonValue v = config.value(f.key);
        if (v.isUndefined() || v.isNull() || (v.isString() && v.toString().isEmpty()))
            continue;
        const QString option = QStringLiteral("--") + f.key;
        switch (f.type) {
        case Type::Boolean:
            if (v.toBool())
                args << option;
            break;
        case Type::Integer:
            args << option << QString::number(qint64(v.toDouble()));
            break;
        case Type::Real:
            args << option << QString::number(v.toDouble(), 'g', 12);
            break;
        default:
            args << option << v.toString();
        }
    }
    return args;
}

std::optional<QJsonObject> resumeConfig(const JobSchema& schema, QJsonObject config,
                                        QString* problem)
{
    const auto tr = [](const char* text) { return QCoreApplication::translate("JobSchema", text); };
    const ConfigField* field = schema.field(QStringLiteral("resume"));
    if (!field) {
        *problem = tr("%1 has no resume setting").arg(schema.title);
        return std::nullopt;
    }
    if (field->type == Type::Boolean) {
        config.insert(field->key, true);
        return config;
    }
    const QString out = config.value(QStringLiteral("out")).toString();
    if (out.isEmpty()) {
        *problem = tr("its settings name no output file; Clone starts the run again");
        return std::nullopt;
    }
    const QString resumeFile = QString::fromStdString(ml::resumePath(out.toStdString()).string());
    for (const QString& file : {resumeFile, out})
        if (QFileInfo(file).isFile()) {
            config.insert(field->key, file);
            return config;
        }
    *problem = tr("its run stopped before its first snapshot (neither %1 nor %2 exists); Clone "
                  "starts it again")
                   .arg(resumeFile, out);
    return std::nullopt;
}

} // namespace hp::ui
