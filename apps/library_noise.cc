#include "library_noise.h"

#include <fcntl.h>
#include <glog/logging.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <streambuf>

namespace roughlabel::apps {
namespace {

int g_real_stderr = STDERR_FILENO;
char g_prefix[128] = "roughlabel: ";  // "roughlabel <command>: ", fixed before any handler runs

// write(2) until done; usable from a signal handler.
void WriteAll(int fd, const char* s, size_t n) {
  while (n > 0) {
    const ssize_t w = write(fd, s, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    s += w;
    n -= static_cast<size_t>(w);
  }
}

void WriteLine(const std::string& message) {
  const std::string line = g_prefix + message + "\n";
  WriteAll(g_real_stderr, line.data(), line.size());
}

// An unbuffered streambuf on a file descriptor (std::cerr is unit-buffered anyway).
class FdStreambuf : public std::streambuf {
 public:
  explicit FdStreambuf(int fd) : fd_(fd) {}

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    WriteAll(fd_, &ch, 1);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    WriteAll(fd_, s, static_cast<size_t>(n));
    return n;
  }

 private:
  int fd_;
};

// glog FATAL (a failed CHECK: a bug) still reaches the user, as one line.
class FatalToRealStderr : public google::LogSink {
 public:
  void send(google::LogSeverity severity, const char* /*full_filename*/, const char* base_filename,
            int line, const google::LogMessageTime& /*time*/, const char* message,
            size_t message_len) override {
    if (severity < google::GLOG_FATAL) return;
    WriteLine("internal error (a bug; please report the command line): " +
              std::string(message, message_len) + " (" + base_filename + ":" +
              std::to_string(line) + ")");
  }
};

void OnCrashSignal(int signal_number) {
  char buf[256];
  const char* name = signal_number == SIGSEGV   ? "SIGSEGV"
                     : signal_number == SIGABRT ? "SIGABRT"
                     : signal_number == SIGBUS  ? "SIGBUS"
                     : signal_number == SIGFPE  ? "SIGFPE"
                                                : "SIGILL";
  // Only async-signal-safe calls: no allocation, no stdio.
  size_t n = 0;
  for (const char* part : {static_cast<const char*>(g_prefix), "crashed (", name,
                           "); this is a bug: please report the command line\n"}) {
    for (; *part != '\0' && n < sizeof(buf); ++part) buf[n++] = *part;
  }
  WriteAll(g_real_stderr, buf, n);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

[[noreturn]] void OnTerminate() {
  std::string what = "std::terminate without an exception";
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
      what = "unknown exception";
    }
  }
  WriteLine("unexpected error: " + what);
  std::_Exit(1);
}

}  // namespace

void InstallLastResortHandlers(const std::string& command) {
  std::snprintf(g_prefix, sizeof(g_prefix), "roughlabel %s: ", command.c_str());
  std::set_terminate(OnTerminate);
  for (int s : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) std::signal(s, OnCrashSignal);
}

bool QuietLibraryStderr() {
  const int real = fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
  if (real < 0) return false;
  const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0) {
    close(real);
    return false;
  }
  // Never freed: std::cerr and glog may still write during static destruction.
  auto* cerr_buf = new FdStreambuf(real);
  g_real_stderr = real;
  std::cerr.rdbuf(cerr_buf);
  std::clog.rdbuf(cerr_buf);
  google::AddLogSink(new FatalToRealStderr);
  dup2(null, STDERR_FILENO);
  close(null);
  return true;
}

}  // namespace roughlabel::apps
