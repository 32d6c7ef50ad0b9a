#pragma once
// SignalWatcher: turns SIGINT/SIGTERM into a callback on an ordinary thread, so stop()
// methods run outside signal context. Construct it before any other thread starts (DDS
// creates threads), so that every thread inherits the blocked mask.

#include <functional>
#include <thread>

namespace evo::cli {

/// Blocks SIGINT and SIGTERM process-wide and calls `on_signal(signo)` from its own thread.
class SignalWatcher {
 public:
  // Not copyable or movable: owns a thread.
  SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;
  ~SignalWatcher();

  /// Sets what happens on a signal (replacing the previous callback).
  void on_signal(std::function<void(int)> callback);

 private:
  std::thread thread_;
};

}  // namespace evo::cli
