// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDC_BENCH_CHILD_PROCESS_H
#define LDC_BENCH_CHILD_PROCESS_H

// Each mesher of a benchmark runs in its own forked child, so that its peak memory is its own
// and not the high-water mark of whatever ran before it in the same process. The child sends
// its figures back as "key value" lines through a pipe.

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ldc_bench {

/// The figures of one child, as text, so that any mix of numbers and words can travel.
class Report
{
public:
  template <class T>
  void put(const std::string& key, const T& value)
  {
    std::ostringstream s;
    s.precision(10);
    s << value;
    std::string v = s.str();
    for(char& c : v) if(c == '\n') c = ' ';
    if(values_.find(key) == values_.end()) order_.push_back(key);
    values_[key] = v;
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  std::string str(const std::string& key, const std::string& def = "-") const
  {
    auto it = values_.find(key);
    return it == values_.end() ? def : it->second;
  }
  double num(const std::string& key, double def = 0) const
  {
    auto it = values_.find(key);
    if(it == values_.end()) return def;
    return std::strtod(it->second.c_str(), nullptr);
  }
  const std::vector<std::string>& keys() const { return order_; }

  std::string serialize() const
  {
    std::string out;
    for(const auto& k : order_) out += k + ' ' + values_.at(k) + '\n';
    return out;
  }
  static Report parse(const std::string& text)
  {
    Report r;
    std::istringstream in(text);
    std::string line;
    while(std::getline(in, line)) {
      const auto sp = line.find(' ');
      if(sp == std::string::npos) continue;
      r.order_.push_back(line.substr(0, sp));
      r.values_[line.substr(0, sp)] = line.substr(sp + 1);
    }
    return r;
  }

private:
  std::vector<std::string> order_;
  std::map<std::string, std::string> values_;
};

/// A field of /proc/self/status in kB (VmHWM: peak resident set, VmRSS: current), 0 if absent.
inline long proc_status_kb(const char* field)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while(std::getline(in, line))
    if(line.compare(0, n, field) == 0 && line.size() > n && line[n] == ':')
      return std::strtol(line.c_str() + n + 1, nullptr, 10);
  return 0;
}

/// Runs `f(report)` in a forked child and returns what it put in the report. An exception in
/// the child becomes the key "error"; a crash becomes "error" too, with the signal.
template <class F>
Report run_in_child(F&& f)
{
  std::fflush(stdout);
  std::fflush(stderr);
  int fd[2];
  if(pipe(fd) != 0) { Report r; r.put("error", "pipe() failed"); return r; }
  const pid_t pid = fork();
  if(pid < 0) { Report r; r.put("error", "fork() failed"); return r; }
  if(pid == 0) {
    close(fd[0]);
    Report r;
    try { f(r); }
    catch(const std::exception& e) { r.put("error", e.what()); }
    catch(...) { r.put("error", "unknown exception"); }
    std::fflush(stdout);
    const std::string s = r.serialize();
    std::size_t done = 0;
    while(done < s.size()) {
      const ssize_t w = write(fd[1], s.data() + done, s.size() - done);
      if(w <= 0) break;
      done += std::size_t(w);
    }
    close(fd[1]);
    // No destructors of the parent's objects in the child, no atexit handlers twice.
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[1 << 16];
  for(;;) {
    const ssize_t n = read(fd[0], buf, sizeof buf);
    if(n <= 0) break;
    text.append(buf, std::size_t(n));
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  Report r = Report::parse(text);
  if(WIFSIGNALED(status) && !r.has("error"))
    r.put("error", std::string("child killed by signal ") + std::to_string(WTERMSIG(status)) + " ("
                   + strsignal(WTERMSIG(status)) + ")");
  return r;
}

} // namespace ldc_bench

#endif
