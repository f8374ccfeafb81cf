// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/embedding/embeddingset.h"

#include <QWidget>

class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;

namespace hp::ui {

class EmbeddingPlot;
class ProjectSession;

/// The embedding map: embeddings from `handprobe embed` (a .npy with an optional label CSV)
/// projected to 2-D with PCA or t-SNE (engine/core/embedding, run as a compute job off the
/// GUI thread), coloured by any label column; a lasso shows the selected crops as a grid,
/// hovering a dot shows its crop. Opening a project loads the newest
/// `<project>.data/embeddings/*.npy`.
class EmbeddingView : public QWidget {
    Q_OBJECT
public:
    explicit EmbeddingView(ProjectSession& session, QWidget* parent = nullptr);

    /// Loads embeddings (replacing the current ones) and computes the PCA map. False with
    /// `error` set when the file cannot be read.
    bool openEmbeddings(const QString& npyPath, QString* error = nullptr);
    /// Uses `set` directly (tests, other views).
    void setEmbeddings(EmbeddingSet set);
    /// Starts the projection chosen in the method box; the map updates when the job ends.
    void computeLayout();

    EmbeddingPlot* plot() const noexcept { return m_plot; }
    QListWidget* grid() const noexcept { return m_grid; }
    QComboBox* methodBox() const noexcept { return m_method; }
    QComboBox* colourBox() const noexcept { return m_colour; }

Q_SIGNALS:
    /// A projection finished and the map shows it.
    void layoutReady();

private:
    void recolour();
    void showSelection(const QVector<int>& indices);
    void loadProjectEmbeddings();

    ProjectSession& m_session;
    EmbeddingSet m_set;
    QVector<float> m_layout;
    EmbeddingPlot* m_plot;
    QListWidget* m_grid;
    QComboBox* m_method;
    QComboBox* m_colour;
    QSpinBox* m_perplexity;
    QPushButton* m_compute;
    QLabel* m_status;
    int m_job = 0;
};

} // namespace hp::ui
