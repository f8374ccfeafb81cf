// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

namespace hp::ui {

/// Where the video view is and how it moves: the current frame, play/pause, speed and the
/// J/K/L shuttle. It only decides which frame should be shown (positionChanged); the view asks
/// the FrameProvider for it. Playback follows the wall clock: at each tick the frame is
/// start + elapsed x fps x rate, so a slow decode drops frames instead of slowing time.
/// GUI-thread object.
class PlaybackController : public QObject {
    Q_OBJECT
public:
    static constexpr double kMinSpeed = 0.25;
    static constexpr double kMaxSpeed = 4.0;

    explicit PlaybackController(QObject* parent = nullptr);

    /// A new video: `frameCount` frames at `fps`; stops and goes to frame 0 (or `start`).
    void setVideo(qint64 frameCount, double fps, qint64 start = 0);
    qint64 frameCount() const noexcept { return m_frameCount; }
    double fps() const noexcept { return m_fps; }

    /// The frame that should be shown, 0..frameCount-1 (0 without a video).
    qint64 position() const noexcept { return m_position; }
    bool isPlaying() const noexcept { return m_rate != 0; }
    /// Signed playback rate: 0 paused, negative backwards (J), magnitude = speed.
    double rate() const noexcept { return m_rate; }
    /// Speed for Space/L playback, 0.25..4.
    double speed() const noexcept { return m_speed; }

public Q_SLOTS:
    /// Goes to `frame` (clamped); keeps playing from there when playing.
    void seek(qint64 frame);
    /// Pauses and moves by `delta` frames (clamped).
    void step(qint64 delta);
    void play();
    void pause();
    void togglePlay();
    /// Sets the speed (clamped to 0.25..4); a running playback continues at it.
    void setSpeed(double speed);
    /// L: plays forwards; pressed again while playing forwards, doubles the speed (up to 4x).
    void shuttleForward();
    /// J: plays backwards; pressed again while playing backwards, doubles the speed.
    void shuttleBackward();
    /// K: pauses.
    void shuttleStop() { pause(); }
    void goToStart() { seek(0); }
    void goToEnd() { seek(m_frameCount - 1); }

Q_SIGNALS:
    void positionChanged(qint64 frame);
    void playingChanged(bool playing);
    void speedChanged(double speed);
    void rateChanged(double rate);

private:
    void setRate(double rate);
    void tick();
    void setPosition(qint64 frame);
    /// Re-anchors the wall clock at the current position (after a seek or a rate change).
    void restartClock();

    qint64 m_frameCount = 0;
    double m_fps = 30;
    qint64 m_position = 0;
    double m_speed = 1;
    double m_rate = 0;
    qint64 m_anchorFrame = 0;
    QElapsedTimer m_clock;
    QTimer m_timer;
};

} // namespace hp::ui
