// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QMainWindow>
#include <QMap>
#include <QString>

class QLabel;
class QMenu;
class QStackedWidget;
class QTreeView;
class QActionGroup;

namespace hp::ui {
class JobRunner;
class LogModel;
class MessageBar;
class ProjectBrowserModel;
class ProjectSession;
} // namespace hp::ui

namespace hp::app {

class Settings;

/// The composition root of the GUI: creates the session, docks (project browser, jobs, log),
/// the message bar, the menus, and the named views of the central area.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(Settings& settings, QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Opens a project; on failure shows a dialog with details (unless `quiet`) and returns
    /// false with the message in `error`.
    bool openProject(const QString& file, QString* error = nullptr, bool quiet = false);
    /// Shows the view `name` ("overview", ...); false when there is no such view.
    bool showView(const QString& name);
    QStringList viewNames() const;
    QString currentViewName() const;

    ui::ProjectSession& session() const noexcept { return *m_session; }

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void addView(const QString& name, const QString& title, const QString& shortcut, QWidget* view);
    void buildMenus();
    void buildDocks();
    void newProject();
    void chooseProject();
    /// Builds the missing scrub proxies of every video of the project as a job (Jobs dock).
    void buildScrubProxies();
    void rebuildRecentMenu();
    void refreshStatus();
    void onProjectOpened();

    Settings& m_settings;
    ui::LogModel* m_log;
    ui::JobRunner* m_jobs;
    ui::ProjectSession* m_session;
    ui::ProjectBrowserModel* m_browserModel;
    ui::MessageBar* m_messageBar;
    QStackedWidget* m_views;
    QMap<QString, QWidget*> m_viewByName;
    QActionGroup* m_viewActions;
    QMenu* m_viewMenu = nullptr;
    QMenu* m_recentMenu = nullptr;
    QLabel* m_statusProject;
};

} // namespace hp::app
