#include "studio/event_hub.h"

namespace gesture::studio {

std::string ClientJson(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string StudioEvent::ToSse() const {
  // The JSON is dumped on one line, so it needs no SSE line continuation.
  return "id: " + std::to_string(seq) + "\nevent: " + type + "\ndata: " + ClientJson(data) + "\n\n";
}

void EventHub::Publish(std::string type, nlohmann::json data) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    events_.push_back({.seq = next_seq_++, .type = std::move(type), .data = std::move(data)});
    while (events_.size() > capacity_) events_.pop_front();
  }
  changed_.notify_all();
}

std::vector<StudioEvent> EventHub::WaitAfter(uint64_t after_seq, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || (!events_.empty() && events_.back().seq > after_seq); });
  std::vector<StudioEvent> out;
  if (closed_) return out;
  for (const StudioEvent& e : events_)
    if (e.seq > after_seq) out.push_back(e);
  return out;
}

void EventHub::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventHub::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

uint64_t EventHub::last_seq() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_seq_ - 1;
}

}  // namespace gesture::studio
