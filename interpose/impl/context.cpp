#include "context.hpp"

#include <unordered_map>
#include <vector>

namespace hdrshim {

namespace {

std::mutex mutex;
std::unordered_map<void*, std::unique_ptr<ContextRecord>>& records() {
  static auto* map = new std::unordered_map<void*, std::unique_ptr<ContextRecord>>();
  return *map;  // never destroyed: hooks may run during the program's exit
}
int next_number = 0;

}  // namespace

ContextRecord* find_context(void* handle) {
  const std::lock_guard lock(mutex);
  const auto it = records().find(handle);
  return it == records().end() ? nullptr : it->second.get();
}

ContextRecord& add_context(Api api, void* handle) {
  const std::lock_guard lock(mutex);
  auto record = std::make_unique<ContextRecord>();
  record->api = api;
  record->handle = handle;
  record->number = next_number++;
  ContextRecord& r = *record;
  // A handle the program reuses may still name a destroyed record some thread has current:
  // that one is kept (small) rather than freed under it.
  static auto* graveyard = new std::vector<std::unique_ptr<ContextRecord>>();
  auto& slot = records()[handle];
  if (slot) graveyard->push_back(std::move(slot));
  slot = std::move(record);
  return r;
}

void remove_context(void* handle) {
  const std::lock_guard lock(mutex);
  records().erase(handle);
}

ContextRecord*& current_context() {
  thread_local ContextRecord* current = nullptr;
  return current;
}

void switch_current(ContextRecord* next) {
  ContextRecord*& current = current_context();
  ContextRecord* previous = current;
  current = next;
  if (previous == next) return;
  if (next) ++next->bound_threads;
  if (previous && --previous->bound_threads == 0 && previous->destroyed)
    remove_context(previous->handle);
}

}  // namespace hdrshim
