// Server-sent events for the studio page: every change of a render's status and every watched file change is
// published once, numbered; a subscriber waits for the events after the last one it saw. The hub keeps the most
// recent `capacity` events, so a page that reconnects (EventSource sends Last-Event-ID) misses nothing recent.
//
//   EventHub hub;
//   hub.Publish("render", {{"id", 3}, {"status", "done"}});
//   std::vector<StudioEvent> events = hub.WaitAfter(0, std::chrono::seconds(15));  // [{seq 1, "render", ...}]
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gesture::studio {

// JSON on one line for a client: invalid UTF-8 that came in with a request (and so into an error message) is
// replaced by U+FFFD instead of failing the answer.
std::string ClientJson(const nlohmann::json& value);

struct StudioEvent {
  uint64_t seq = 0;  // 1, 2, ...; the SSE `id:`
  std::string type;  // the SSE `event:` ("render", "files_changed", "clip_saved")
  nlohmann::json data;

  // "id: 3\nevent: render\ndata: {...}\n\n"
  std::string ToSse() const;
};

class EventHub {
 public:
  explicit EventHub(size_t capacity = 256) : capacity_(capacity) {}

  void Publish(std::string type, nlohmann::json data);
  // The kept events with seq > after_seq; waits up to `timeout` for one when there is none. Empty after Close().
  std::vector<StudioEvent> WaitAfter(uint64_t after_seq, std::chrono::milliseconds timeout);
  // Wakes every waiter for good (the server is stopping).
  void Close();
  bool closed() const;
  uint64_t last_seq() const;

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<StudioEvent> events_;
  uint64_t next_seq_ = 1;
  bool closed_ = false;
};

}  // namespace gesture::studio
