#include "reflexplan/maps/shared_map.hpp"

namespace reflexplan::maps {

SharedMap::SharedMap(const OccupancyMap& initial, std::size_t history)
    : resolution_(initial.resolution()),
      history_limit_(history == 0 ? 1 : history),
      current_(std::make_shared<const octomap::OcTree>(initial.tree())) {}

MapSnapshot SharedMap::snapshot() const {
  std::lock_guard lock(publish_mutex_);
  return {current_, stamp_};
}

std::uint64_t SharedMap::stamp() const {
  std::lock_guard lock(publish_mutex_);
  return stamp_;
}

std::uint64_t SharedMap::update(const std::function<Aabb(octomap::OcTree&)>& edit) {
  std::lock_guard writer(writer_mutex_);
  std::shared_ptr<const octomap::OcTree> base;
  {
    std::lock_guard lock(publish_mutex_);
    base = current_;
  }
  // Only this thread writes, so `base` stays the current version until we publish; copying it
  // while readers query it is safe because nobody mutates a published tree.
  auto next = std::make_shared<octomap::OcTree>(*base);
  const Aabb region = edit(*next);
  std::shared_ptr<const octomap::OcTree> published = std::move(next);
  std::lock_guard lock(publish_mutex_);
  current_ = std::move(published);
  ++stamp_;
  history_.push_back({stamp_, region});
  while (history_.size() > history_limit_) history_.pop_front();
  return stamp_;
}

ChangeSummary SharedMap::changes_since(std::uint64_t since) const {
  std::lock_guard lock(publish_mutex_);
  ChangeSummary s;
  s.up_to = stamp_;
  if (since >= stamp_) return s;
  // History holds stamps (stamp_ - history_.size(), stamp_]; it must include since + 1.
  const std::uint64_t oldest = history_.empty() ? stamp_ + 1 : history_.front().stamp;
  s.complete = oldest <= since + 1;
  for (const Change& c : history_)
    if (c.stamp > since) s.region.extend(c.region);
  return s;
}

}  // namespace reflexplan::maps
