#include "cli/signals.hpp"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <mutex>

namespace evo::cli {

namespace {
std::mutex callback_mutex;
std::function<void(int)> callback;
}  // namespace

SignalWatcher::SignalWatcher() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);  // only used to end the watcher thread
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([set] {
    while (true) {
      int signo = 0;
      if (sigwait(&set, &signo) != 0) continue;
      if (signo == SIGUSR1) return;
      std::lock_guard<std::mutex> lock(callback_mutex);
      if (callback) callback(signo);
    }
  });
}

SignalWatcher::~SignalWatcher() {
  pthread_kill(thread_.native_handle(), SIGUSR1);
  thread_.join();
}

void SignalWatcher::on_signal(std::function<void(int)> cb) {
  std::lock_guard<std::mutex> lock(callback_mutex);
  callback = std::move(cb);
}

}  // namespace evo::cli
