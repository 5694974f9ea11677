#pragma once
// What the two halves of anv1::mpi share on the wire (internal, not installed): the message tags, the
// job-wide failure flags, byte buffers, the MPI calls as exceptions, the waiting rank's pause, and the
// test faults. MpiTask (a generation's chunks) and run_jobs (whole runs) speak through it to one serve()
// loop per worker rank.

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <list>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "anv1/mpi/errors.hpp"

namespace anv1::mpi::wire {

// Tags: rank 0 -> workers, then workers -> rank 0.
constexpr int kTagTask = 11, kTagRelease = 12, kTagWork = 13, kTagStop = 14;
constexpr int kTagRunsOpen = 15, kTagRun = 16;
constexpr int kTagResult = 21, kTagError = 22;
constexpr int kTagRunsReady = 23, kTagRunDone = 24, kTagRunsAlive = 25;

// Once a rank has failed, nothing waits on the others any more (the job is being ended).
inline std::atomic<bool> g_failed{false};
// Rank 0 inside MpiTask::evaluate or run_jobs: workers may hold work and results may be on their way.
inline std::atomic<bool> g_in_flight{false};

using Clock = std::chrono::steady_clock;

// An MPI call's error (MPI_ERRORS_RETURN is set) as an exception naming the call: the job then ends
// through the caller's abort, with our line, rather than a code nobody reads.
inline void ok(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  g_failed = true;
  char text[MPI_MAX_ERROR_STRING] = {0};
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw std::runtime_error(std::string("MPI: ") + call + " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

// Seconds for a message, as the user gives them ("600", "2.5").
inline std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", s);
  return b;
}

// A flat byte buffer; values are copied in and out with memcpy (the ranks share one build and ABI).
struct Buffer {
  std::vector<char> bytes;
  template <class T>
  void put(const T* p, std::size_t n) {
    const auto* c = reinterpret_cast<const char*>(p);
    bytes.insert(bytes.end(), c, c + n * sizeof(T));
  }
  template <class T>
  void put(T v) { put(&v, 1); }
  // A length-prefixed string.
  void put_string(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    put(s.data(), s.size());
  }
};

struct Reader {
  const std::vector<char>& bytes;
  std::size_t at = 0;
  template <class T>
  void get(T* p, std::size_t n) {
    if (n > (bytes.size() - at) / sizeof(T)) throw std::runtime_error("anv1::mpi: truncated message");
    std::memcpy(p, bytes.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
  template <class T>
  T get() {
    T v;
    get(&v, 1);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > bytes.size() - at) throw std::runtime_error("anv1::mpi: truncated message");
    std::string s(bytes.data() + at, static_cast<std::size_t>(n));
    at += static_cast<std::size_t>(n);
    return s;
  }
};

// A message in flight from this rank: the buffer lives until MPI is done with it.
struct Outgoing {
  Buffer buf;
  MPI_Request request = MPI_REQUEST_NULL;
};

inline void send_now(int dest, int tag, const Buffer& b) {
  ok(MPI_Send(b.bytes.data(), static_cast<int>(b.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

// Sends `b` without waiting; `out` keeps it alive. Returns its size.
inline std::size_t send_later(std::list<Outgoing>& out, int dest, int tag, Buffer b) {
  out.push_back({std::move(b), MPI_REQUEST_NULL});
  Outgoing& o = out.back();
  ok(MPI_Isend(o.buf.bytes.data(), static_cast<int>(o.buf.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD,
               &o.request),
     "MPI_Isend");
  return o.buf.bytes.size();
}

// Frees the sends MPI has finished with.
inline void reap(std::list<Outgoing>& out) {
  for (auto it = out.begin(); it != out.end();) {
    int done = 0;
    ok(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    it = done ? out.erase(it) : std::next(it);
  }
}

// Receives the message `st` announced.
inline std::vector<char> receive(const MPI_Status& st) {
  int count = 0;
  ok(MPI_Get_count(&st, MPI_BYTE, &count), "MPI_Get_count");
  std::vector<char> bytes(static_cast<std::size_t>(count));
  ok(MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return bytes;
}

// A waiting rank polls rather than blocking in MPI (Open MPI's blocking calls spin at full speed): first
// it yields for about a millisecond, so that a message in a busy exchange is seen within microseconds,
// then it sleeps longer and longer (up to 1 ms), leaving its core to the ranks and threads that compute
// (this host is oversubscribed by design in the tests).
inline void pause(int& idle_rounds) {
  ++idle_rounds;
  if (idle_rounds < 2000) {
    std::this_thread::yield();
    return;
  }
  const int us = std::min(1000, 20 << std::min((idle_rounds - 2000) / 100, 6));
  std::this_thread::sleep_for(std::chrono::microseconds(us));
}

// kTagError's payload: one byte ('2': the rank's input was refused, BadInput; '1': a failure at run
// time), then the rank's message.
inline Buffer error_message(bool bad_input, const std::string& what) {
  Buffer b;
  b.put(bad_input ? '2' : '1');
  b.put(what.data(), what.size());
  return b;
}
inline RankError rank_error(int rank, const std::vector<char>& msg) {
  g_failed = true;
  const bool bad_input = !msg.empty() && msg[0] == '2';
  return RankError(rank, bad_input, std::string(msg.begin() + (msg.empty() ? 0 : 1), msg.end()));
}

// ANV1_MPI_TEST_FAULT: "throw|kill:rank=R:generation=G" fires on receiving generation G's work,
// "throw|kill|stop:rank=R:run=K" on receiving the rank's K-th whole run (0-based).
struct Fault {
  enum class Action { None, Throw, Kill, Stop };  // Stop: SIGSTOP, a rank that hangs rather than dies
  Action action = Action::None;
  int rank = -1, generation = -1, run = -1;

  bool fires_at_generation(int on_rank, int g) const { return action != Action::None && rank == on_rank && generation == g; }
  bool fires_at_run(int on_rank, int k) const { return action != Action::None && rank == on_rank && run == k; }
  // Carries it out `where` ("generation 3", "run 1 of rank 1"): the signal, else (or once a stopped rank
  // is continued) the exception.
  [[noreturn]] void fire(const std::string& where) const {
    if (action == Action::Kill) std::raise(SIGKILL);
    if (action == Action::Stop) std::raise(SIGSTOP);  // hangs here, silent, until the job ends it
    throw std::runtime_error("fault injected by ANV1_MPI_TEST_FAULT in " + where);
  }
};

inline Fault parse_fault(const std::string& s) {
  Fault f;
  if (s.empty()) return f;
  char what[16] = {0}, when[16] = {0};
  int at = -1;
  const bool parsed = std::sscanf(s.c_str(), "%15[a-z]:rank=%d:%15[a-z]=%d", what, &f.rank, when, &at) == 4;
  const std::string action = what, unit = when;
  if (action == "throw") f.action = Fault::Action::Throw;
  else if (action == "kill") f.action = Fault::Action::Kill;
  else if (action == "stop") f.action = Fault::Action::Stop;
  if (!parsed || f.action == Fault::Action::None || (unit != "generation" && unit != "run") ||
      (f.action == Fault::Action::Stop && unit != "run"))
    throw std::invalid_argument("ANV1_MPI_TEST_FAULT must be throw|kill:rank=R:generation=G or throw|kill|stop:rank=R:run=K, got '" +
                                s + "'");
  (unit == "run" ? f.run : f.generation) = at;
  return f;
}

}  // namespace anv1::mpi::wire
