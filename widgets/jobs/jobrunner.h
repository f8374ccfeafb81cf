// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QString>
#include <QThreadPool>

#include <functional>
#include <memory>
#include <unordered_map>

namespace hp::core {
class Feedback;
}

namespace hp::ui {

class JobListModel;

/// How a job ended. `message` is one line for the job dock and message bar; `detail` is the
/// full text for the log and "Show details".
struct JobOutcome {
    enum class Status { Succeeded, Failed, Canceled };
    Status status = Status::Succeeded;
    QString message;
    QString detail;
};

/// The work of a job: a blocking engine call. It reports through the Feedback, throws on
/// failure and throws core::CanceledError (via Feedback::throwIfCanceled) when cancelled.
using JobFunction = std::function<void(core::Feedback&)>;

/// Runs engine work off the GUI thread and reports on it on the GUI thread. Compute jobs
/// (training, inference, mining) run one at a time on their own pool so they never compete
/// for the device, on a thread 10 nice steps below the caller's (Linux; the threads a job
/// creates inherit it), so they never take the GUI thread's turns; I/O jobs (thumbnails,
/// exports) run on a second small pool. No exception crosses into the event loop: failures
/// become a JobOutcome.
///
/// The destructor cancels every job and waits for them.
class JobRunner : public QObject {
    Q_OBJECT
public:
    enum class Pool { Compute, Io };

    explicit JobRunner(QObject* parent = nullptr);
    ~JobRunner() override;

    /// Starts `work` and returns the job id (also the row key in model()).
    int submit(const QString& title, JobFunction work, Pool pool = Pool::Compute);
    /// Asks a job to stop; it stops at its next Feedback check.
    void cancel(int jobId);
    void cancelAll();
    /// Blocks until every job has finished (tests, shutdown).
    void waitForDone();

    JobListModel* model() const noexcept { return m_model; }

Q_SIGNALS:
    void jobStarted(int jobId);
    void jobProgress(int jobId, double fraction, const QString& stage, const QString& rateText);
    void jobFinished(int jobId, const hp::ui::JobOutcome& outcome);

private:
    struct Running;
    void finishJob(int jobId, const JobOutcome& outcome);

    QThreadPool m_computePool;
    QThreadPool m_ioPool;
    JobListModel* m_model;
    int m_nextId = 1;
    std::unordered_map<int, std::shared_ptr<Running>> m_running;
};

} // namespace hp::ui
