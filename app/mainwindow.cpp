// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/mainwindow.h"

#include "app/scrubproxies.h"
#include "app/settings.h"
#include "app/version.h"
#include "core/base/threadpriority.h"
#include "db/project.h"
#include "widgets/common/messagebar.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobpanel.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/models/projectbrowsermodel.h"
#include "widgets/overview/projectoverview.h"
#include "widgets/tracks/trackfilmstrip.h"
#include "widgets/views/browserview.h"
#include "widgets/views/embeddingview.h"
#include "widgets/views/evalview.h"
#include "widgets/views/heatmapview.h"
#include "widgets/views/neighboursview.h"
#include "widgets/views/roiview.h"
#include "widgets/views/statesview.h"
#include "widgets/views/tracksview.h"
#include "widgets/views/trainingview.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTableView>
#include <QTreeView>
#include <QVBoxLayout>

#include <exception>
#include <thread>

namespace hp::app {
namespace {
/// Height of the Jobs/Log dock when no saved layout exists: a few job rows.
constexpr int kDefaultJobDockHeight = 110;
} // namespace

MainWindow::MainWindow(Settings& settings, QWidget* parent)
    : QMainWindow(parent)
    , m_settings(settings)
    , m_log(new ui::LogModel(this))
    , m_jobs(new ui::JobRunner(this))
    , m_session(new ui::ProjectSession(m_jobs, m_log, this))
    , m_browserModel(new ui::ProjectBrowserModel(this))
    , m_messageBar(new ui::MessageBar(this))
    , m_views(new QStackedWidget(this))
    , m_viewActions(new QActionGroup(this))
    , m_statusProject(new QLabel(this))
{
    setWindowTitle(QStringLiteral("HandProbe"));
    setWindowIcon(QIcon(QStringLiteral(":/icons/handprobe.svg")));
    m_log->installEngineSink();

    auto* central = new QWidget(this);
    auto* layout = new QVBoxLayout(central);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(m_messageBar);
    layout->addWidget(m_views, 1);
    setCentralWidget(central);

    buildMenus();
    buildDocks();
    addView(QStringLiteral("overview"), tr("&Overview"), QStringLiteral("Ctrl+1"),
            new ui::ProjectOverview(*m_session, this));
    auto* browserView = new ui::BrowserView(*m_session, this);
    addView(QStringLiteral("browser"), tr("&Browser"), QStringLiteral("Ctrl+2"), browserView);
    auto* tracksView = new ui::TracksView(*m_session, this);
    addView(QStringLiteral("tracks"), tr("&Tracks"), QStringLiteral("Ctrl+3"), tracksView);
    connect(tracksView, &ui::TracksView::browseRequested, this,
            [this, browserView](qint64 video, qint64 frame, qint64 track) {
                if (browserView->openVideo(video, frame, track))
                    showView(QStringLiteral("browser"));
            });
    auto* statesView = new ui::StatesView(*m_session, this);
    statesView->setAnnotator(m_settings.annotatorName());
    addView(QStringLiteral("states"), tr("&States"), QStringLiteral("Ctrl+4"), statesView);
    addView(QStringLiteral("roi"), tr("&ROI"), QStringLiteral("Ctrl+5"),
            new ui::RoiView(*m_session, this));

    addView(QStringLiteral("training"), tr("T&raining"), QStringLiteral("Ctrl+6"),
            new ui::TrainingView(*m_session, this));
    auto* heatmapView = new ui::HeatmapView(*m_session, this);
    addView(QStringLiteral("heatmap"), tr("&Heatmaps"), QStringLiteral("Ctrl+7"), heatmapView);
    connect(browserView, &ui::BrowserView::heatmapRequested, this,
            [this, heatmapView](const QImage& image, const QString& video, qint64 frame) {
                heatmapView->setSourceFrame(image, video, frame);
                showView(QStringLiteral("heatmap"));
                heatmapView->compute(); // says in its status line what is missing
            });
    addView(QStringLiteral("embedding"), tr("&Embedding map"), QStringLiteral("Ctrl+8"),
            new ui::EmbeddingView(*m_session, this));
    auto* neighboursView = new ui::NeighboursView(*m_session, this);
    addView(QStringLiteral("neighbours"), tr("&Neighbours"), QStringLiteral("Ctrl+9"),
            neighboursView);
    connect(neighboursView, &ui::NeighboursView::browseRequested, this,
            [this, browserView](qint64 video, qint64 frame, qint64 track) {
                if (browserView->openVideo(video, frame, track))
                    showView(QStringLiteral("browser"));
            });
    // A right-click on a filmstrip crop shows its neighbours (strips are named by segment).
    connect(tracksView->filmstrip(), &ui::TrackFilmstrip::cropRequested, this,
            [this, neighboursView](const QString& objectPath, int position) {
                if (neighboursView->showNeighbours(
                        {QFileInfo(objectPath).completeBaseName(), position}))
                    showView(QStringLiteral("neighbours"));
            });
    connect(statesView, &ui::StatesView::neighboursRequested, this,
            [this, neighboursView](const QString& file) {
                neighboursView->showNeighboursOfId(file);
                showView(QStringLiteral("neighbours")); // the status line says when it is absent
            });
    addView(QStringLiteral("eval"), tr("E&valuation"), QStringLiteral("Ctrl+0"),
            new ui::EvalView(*m_session, this));

    statusBar()->addPermanentWidget(m_statusProject);
    connect(m_session, &ui::ProjectSession::projectOpened, this, &MainWindow::onProjectOpened);
    connect(m_session, &ui::ProjectSession::integrityChecked, this, [this](const QString& problem) {
        if (problem.isEmpty()) {
            statusBar()->showMessage(tr("Project file checked: no damage found"), 5000);
            return;
        }
        statusBar()->clearMessage();
        m_log->append(core::LogLevel::Error, QStringLiteral("project"), problem);
        // Nothing more may be written into a damaged file: the session goes on read-only.
        const std::filesystem::path file = m_session->project()->file();
        try {
            m_session->setProject(ui::openProjectOffThread(file, /*readOnly=*/true));
        } catch (const std::exception&) {
            m_session->closeProject();
        }
        QMessageBox box(QMessageBox::Critical, tr("Project file is damaged"),
                        tr("The background check of %1 found damage. The project stays open "
                           "read-only so nothing more is written into the file; restore a "
                           "backup, or copy out what you need.")
                            .arg(QString::fromStdString(file.filename().string())),
                        QMessageBox::Ok, this);
        box.setDetailedText(problem);
        box.exec();
    });
    connect(m_session, &ui::ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("videos") && m_session->project())
            m_browserModel->reload(m_session->project()->connection());
        refreshStatus();
    });
    connect(m_jobs, &ui::JobRunner::jobFinished, this, [this](int, const ui::JobOutcome& outcome) {
        if (outcome.status == ui::JobOutcome::Status::Failed) {
            m_messageBar->push(ui::MessageBar::Level::Critical, tr("Job failed:"), outcome.message);
            m_log->append(core::LogLevel::Error, QStringLiteral("jobs"),
                          outcome.detail.isEmpty() ? outcome.message : outcome.detail);
        }
    });

    resize(1400, 900);
    if (const QByteArray geometry = m_settings.windowGeometry(); !geometry.isEmpty())
        restoreGeometry(geometry);
    if (const QByteArray state = m_settings.windowState(); !state.isEmpty())
        restoreState(state);
    else if (auto* jobs = findChild<QDockWidget*>(QStringLiteral("jobDock")))
        resizeDocks({jobs}, {kDefaultJobDockHeight}, Qt::Vertical); // the views get the height
    refreshStatus();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus()
{
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(QIcon(QStringLiteral(":/icons/new.svg")), tr("&New project…"),
                    QKeySequence::New, this, &MainWindow::newProject);
    file->addAction(QIcon(QStringLiteral(":/icons/open.svg")), tr("&Open project…"),
                    QKeySequence::Open, this, &MainWindow::chooseProject);
    m_recentMenu = file->addMenu(tr("Open &recent"));
    rebuildRecentMenu();
    file->addSeparator();
    file->addAction(tr("&Close project"), this, [this] {
        m_session->closeProject();
        m_browserModel->clear();
        refreshStatus();
    });
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    QMenu* projectMenu = menuBar()->addMenu(tr("&Project"));
    projectMenu->addAction(tr("Build &scrub proxies"), this, &MainWindow::buildScrubProxies)
        ->setObjectName(QStringLiteral("buildScrubProxiesAction"));

    m_viewMenu = menuBar()->addMenu(tr("&View"));

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About HandProbe"), this, [this] {
        QMessageBox::about(this, tr("About HandProbe"),
                           tr("<h3>HandProbe %1</h3><p>Learn how objects work by watching hands "
                              "in egocentric video: an implementation of <i>Human Hands as Probes "
                              "for Interactive Object Understanding</i> (CVPR 2022) with a "
                              "research workbench around it.</p>")
                               .arg(QLatin1String(kVersion)));
    });
}

void MainWindow::buildDocks()
{
    auto* browserDock = new QDockWidget(tr("Project"), this);
    browserDock->setObjectName(QStringLiteral("projectDock"));
    auto* browser = new QTreeView(browserDock);
    browser->setModel(m_browserModel);
    browser->setUniformRowHeights(true);
    browser->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    browserDock->setWidget(browser);
    // A video picked in the project dock opens in the browser view.
    connect(browser->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this](const QModelIndex& index) {
                const qint64 id = index.data(ui::ProjectBrowserModel::VideoIdRole).toLongLong();
                auto* view =
                    qobject_cast<ui::BrowserView*>(m_viewByName.value(QStringLiteral("browser")));
                if (id && view && view->openVideo(id))
                    showView(QStringLiteral("browser"));
            });
    addDockWidget(Qt::LeftDockWidgetArea, browserDock);

    auto* jobDock = new QDockWidget(tr("Jobs"), this);
    jobDock->setObjectName(QStringLiteral("jobDock"));
    jobDock->setWidget(new ui::JobPanel(*m_jobs, jobDock));
    addDockWidget(Qt::BottomDockWidgetArea, jobDock);

    auto* logDock = new QDockWidget(tr("Log"), this);
    logDock->setObjectName(QStringLiteral("logDock"));
    auto* logView = new QTableView(logDock);
    logView->setModel(m_log);
    logView->verticalHeader()->hide();
    logView->horizontalHeader()->setStretchLastSection(true);
    logView->setSelectionBehavior(QAbstractItemView::SelectRows);
    connect(m_log, &QAbstractItemModel::rowsInserted, logView, &QTableView::scrollToBottom);
    logDock->setWidget(logView);
    addDockWidget(Qt::BottomDockWidgetArea, logDock);
    tabifyDockWidget(jobDock, logDock);
    jobDock->raise();

    m_viewMenu->addAction(browserDock->toggleViewAction());
    m_viewMenu->addAction(jobDock->toggleViewAction());
    m_viewMenu->addAction(logDock->toggleViewAction());
    m_viewMenu->addSeparator();
}

void MainWindow::addView(const QString& name, const QString& title, const QString& shortcut,
                         QWidget* view)
{
    view->setObjectName(name + QStringLiteral("View"));
    m_views->addWidget(view);
    m_viewByName.insert(name, view);
    QAction* action = m_viewMenu->addAction(title);
    action->setCheckable(true);
    action->setShortcut(QKeySequence(shortcut));
    action->setData(name);
    m_viewActions->addAction(action);
    connect(action, &QAction::triggered, this, [this, name] { showView(name); });
    if (m_viewByName.size() == 1)
        showView(name);
}

bool MainWindow::showView(const QString& name)
{
    QWidget* view = m_viewByName.value(name);
    if (!view)
        return false;
    // A stack is as wide as its widest page; let only the page shown set the window's minimum
    // size, so a wide view does not force every other view (and small screens) to its width.
    for (int i = 0; i < m_views->count(); ++i) {
        QWidget* page = m_views->widget(i);
        page->setSizePolicy(page == view ? QSizePolicy::Preferred : QSizePolicy::Ignored,
                            page == view ? QSizePolicy::Preferred : QSizePolicy::Ignored);
    }
    m_views->setCurrentWidget(view);
    // Hidden pages do not propagate geometry changes; recompute the stack's size now.
    m_views->layout()->invalidate();
    m_views->updateGeometry();
    for (QAction* action : m_viewActions->actions())
        action->setChecked(action->data().toString() == name);
    return true;
}

QStringList MainWindow::viewNames() const
{
    return m_viewByName.keys();
}

QString MainWindow::currentViewName() const
{
    return m_viewByName.key(m_views->currentWidget());
}

bool MainWindow::openProject(const QString& file, QString* error, bool quiet)
{
    try {
        // The quick open (a few pages) off the GUI thread, which keeps painting meanwhile; the
        // full integrity check, which reads every page (seconds for a large file), runs in
        // the background while the project is in use.
        m_statusProject->setText(tr("Opening %1…").arg(QFileInfo(file).fileName()));
        std::unique_ptr<db::Project> project = ui::openProjectOffThread(file.toStdString());
        m_session->setProject(std::move(project));
        m_session->startIntegrityCheck();
        statusBar()->showMessage(tr("Checking project file…"));
        m_settings.addRecentProject(file);
        rebuildRecentMenu();
        return true;
    } catch (const std::exception& e) {
        const QString message = QString::fromUtf8(e.what());
        if (error)
            *error = message;
        m_log->append(core::LogLevel::Error, QStringLiteral("project"), message);
        refreshStatus();
        if (!quiet) {
            QMessageBox box(
                QMessageBox::Critical, tr("Cannot open project"),
                tr("The project %1 could not be opened.").arg(QFileInfo(file).fileName()),
                QMessageBox::Ok, this);
            box.setDetailedText(message);
            box.exec();
        }
        return false;
    }
}

void MainWindow::onProjectOpened()
{
    db::Project* project = m_session->project();
    m_browserModel->reload(project->connection());
    setWindowTitle(QStringLiteral("%1%2 — HandProbe")
                       .arg(QString::fromStdString(project->file().filename().string()),
                            project->connection().readOnly() ? tr(" (read-only)") : QString()));
    refreshStatus();
}

void MainWindow::refreshStatus()
{
    db::Project* project = m_session->project();
    if (!project) {
        m_statusProject->setText(tr("No project"));
        setWindowTitle(QStringLiteral("HandProbe"));
        return;
    }
    const db::ProjectInfo info = project->info();
    m_statusProject->setText(tr("%1 videos · %2 tracks · %3 labels · schema v%4")
                                 .arg(info.videos)
                                 .arg(info.objectTracks)
                                 .arg(info.stateLabels)
                                 .arg(info.schemaVersion));
}

void MainWindow::buildScrubProxies()
{
    const db::Project* project = m_session->project();
    if (!project) {
        statusBar()->showMessage(tr("Open a project first"), 5000);
        return;
    }
    const std::filesystem::path file = project->file();
    // On the I/O pool: hours of decoding must not hold back training or heatmaps on the
    // compute pool. On a thread of its own at nice 19 (a pool thread would keep that priority
    // for later jobs), so it takes what the GUI and other work leave. A player showing a
    // video whose proxy this job is building waits for it and then uses it.
    m_jobs->submit(
        tr("Build scrub proxies"),
        [file](core::Feedback& feedback) {
            std::exception_ptr failure;
            std::thread worker([&] {
                core::setThreadNice(19);
                try {
                    buildAllScrubProxies(file, feedback);
                } catch (...) {
                    failure = std::current_exception();
                }
            });
            worker.join();
            if (failure)
                std::rethrow_exception(failure);
        },
        ui::JobRunner::Pool::Io);
}

void MainWindow::newProject()
{
    QString file = QFileDialog::getSaveFileName(this, tr("New project"), m_settings.lastDirectory(),
                                                tr("HandProbe projects (*.handprobe)"));
    if (file.isEmpty())
        return;
    if (!file.endsWith(QLatin1String(".handprobe")))
        file += QStringLiteral(".handprobe");
    m_settings.setLastDirectory(QFileInfo(file).absolutePath());
    try {
        db::Project::create(file.toStdString());
    } catch (const std::exception& e) {
        QMessageBox box(QMessageBox::Critical, tr("Cannot create project"),
                        tr("The project could not be created."), QMessageBox::Ok, this);
        box.setDetailedText(QString::fromUtf8(e.what()));
        box.exec();
        return;
    }
    openProject(file);
}

void MainWindow::chooseProject()
{
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Open project"), m_settings.lastDirectory(),
                                     tr("HandProbe projects (*.handprobe)"));
    if (file.isEmpty())
        return;
    m_settings.setLastDirectory(QFileInfo(file).absolutePath());
    openProject(file);
}

void MainWindow::rebuildRecentMenu()
{
    m_recentMenu->clear();
    const QStringList recent = m_settings.recentProjects();
    for (const QString& file : recent)
        m_recentMenu->addAction(file, this, [this, file] { openProject(file); });
    m_recentMenu->setEnabled(!recent.isEmpty());
}

void MainWindow::closeEvent(QCloseEvent* event)
{
    m_settings.setWindowGeometry(saveGeometry());
    m_settings.setWindowState(saveState());
    m_jobs->cancelAll();
    event->accept();
}

} // namespace hp::app
