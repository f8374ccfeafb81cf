// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/jobs/jobrunner.h"

#include "core/base/error.h"
#include "core/base/threadpriority.h"
#include "widgets/jobs/joblistmodel.h"
#include "widgets/jobs/promisefeedback.h"

#include <QFutureWatcher>
#include <QtConcurrent/QtConcurrentRun>

namespace hp::ui {
namespace {

/// Compute jobs run in the GUI's process and so in its scheduling group (Linux autogroup: one
/// per session; the detached `handprobe` training jobs have their own). At equal nice their
/// LibTorch threads took the GUI thread's turns: event-loop gaps of 90-160 ms and a p99 of
/// 25 ms while a heatmap or embed job ran, 9 ms while a training process did. The compute
/// thread, and the threads it creates from then on (LibTorch's and OpenMP's pools), run this
/// much nicer; that only changes the shares inside this process, so a job is not slower
/// unless the GUI thread has work.
constexpr int kComputeNice = 10;

/// Lowers the calling thread's priority by kComputeNice, once per thread.
void lowerComputeThreadPriority()
{
    thread_local bool lowered = false;
    if (lowered)
        return;
    lowered = true;
    core::setThreadNice(core::threadNice() + kComputeNice);
}

} // namespace

struct JobRunner::Running {
    QFuture<JobOutcome> future;
};

JobRunner::JobRunner(QObject* parent)
    : QObject(parent)
    , m_model(new JobListModel(this))
{
    m_computePool.setMaxThreadCount(1);
    m_ioPool.setMaxThreadCount(2);
    connect(this, &JobRunner::jobStarted, m_model, &JobListModel::setRunning);
    connect(this, &JobRunner::jobProgress, m_model, &JobListModel::setProgress);
}

JobRunner::~JobRunner()
{
    cancelAll();
    waitForDone();
}

int JobRunner::submit(const QString& title, JobFunction work, Pool pool)
{
    const int id = m_nextId++;
    m_model->addJob(id, title);
    // The destructor waits for the pools, so `this` outlives every job body; queued calls
    // posted to it are dropped if it is gone.
    auto body = [this, id, pool, work = std::move(work)](QPromise<JobOutcome>& promise) {
        if (pool == Pool::Compute)
            lowerComputeThreadPriority();
        QMetaObject::invokeMethod(this, [this, id] { Q_EMIT jobStarted(id); });
        PromiseFeedback feedback(promise,
                                 [this, id](double f, const QString& stage, const QString& rate) {
                                     QMetaObject::invokeMethod(this, [this, id, f, stage, rate] {
                                         Q_EMIT jobProgress(id, f, stage, rate);
                                     });
                                 });
        JobOutcome outcome;
        try {
            feedback.throwIfCanceled();
            work(feedback);
        } catch (const core::CanceledError&) {
            outcome.status = JobOutcome::Status::Canceled;
            outcome.message = QObject::tr("cancelled");
        } catch (const std::exception& e) {
            outcome.status = JobOutcome::Status::Failed;
            outcome.message = QString::fromUtf8(e.what()).section(QLatin1Char('\n'), 0, 0);
            outcome.detail = QString::fromUtf8(e.what());
        } catch (...) {
            outcome.status = JobOutcome::Status::Failed;
            outcome.message = QObject::tr("unknown error");
        }
        promise.addResult(outcome);
    };
    QThreadPool* threadPool = pool == Pool::Compute ? &m_computePool : &m_ioPool;
    auto running = std::make_shared<Running>();
    running->future = QtConcurrent::run(threadPool, std::move(body));
    m_running.emplace(id, running);

    auto* watcher = new QFutureWatcher<JobOutcome>(this);
    connect(watcher, &QFutureWatcher<JobOutcome>::finished, this, [this, watcher, id] {
        JobOutcome outcome;
        if (watcher->future().resultCount() > 0)
            outcome = watcher->future().result();
        else
            outcome = {JobOutcome::Status::Canceled, tr("cancelled"), {}};
        watcher->deleteLater();
        finishJob(id, outcome);
    });
    watcher->setFuture(running->future);
    return id;
}

void JobRunner::finishJob(int jobId, const JobOutcome& outcome)
{
    m_running.erase(jobId);
    static const char* const names[] = {"succeeded", "failed", "canceled"};
    m_model->setFinished(jobId, QString::fromLatin1(names[int(outcome.status)]), outcome.message);
    Q_EMIT jobFinished(jobId, outcome);
}

void JobRunner::cancel(int jobId)
{
    if (auto it = m_running.find(jobId); it != m_running.end())
        it->second->future.cancel();
}

void JobRunner::cancelAll()
{
    for (auto& [id, running] : m_running)
        running->future.cancel();
}

void JobRunner::waitForDone()
{
    m_computePool.waitForDone();
    m_ioPool.waitForDone();
}

} // namespace hp::ui
