#include "context.hpp"

#include <algorithm>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace hdrshim {

namespace {

std::mutex mutex;
std::unordered_map<void*, std::unique_ptr<ContextRecord>>& records() {
  static auto* map = new std::unordered_map<void*, std::unique_ptr<ContextRecord>>();
  return *map;  // never destroyed: hooks may run during the program's exit
}
std::vector<std::unique_ptr<ContextRecord>>& graveyard() {
  static auto* records = new std::vector<std::unique_ptr<ContextRecord>>();
  return *records;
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
  // that one moves aside until it is removed itself.
  auto& slot = records()[handle];
  if (slot) graveyard().push_back(std::move(slot));
  slot = std::move(record);
  return r;
}

void remove_context(ContextRecord* record) {
  const std::lock_guard lock(mutex);
  const auto it = records().find(record->handle);
  if (it != records().end() && it->second.get() == record) {
    records().erase(it);
    return;
  }
  auto& aside = graveyard();
  aside.erase(std::remove_if(aside.begin(), aside.end(),
                             [record](const auto& r) { return r.get() == record; }),
              aside.end());
}

ContextRecord*& current_context() {
  thread_local ContextRecord* current = nullptr;
  return current;
}

ContextRecord* switch_current(ContextRecord* next) {
  ContextRecord*& current = current_context();
  ContextRecord* previous = current;
  current = next;
  if (previous == next) return nullptr;
  if (next) ++next->bound_threads;
  if (previous && --previous->bound_threads == 0 && previous->destroyed) return previous;
  return nullptr;
}

bool claim_release(ContextRecord& record) {
  return !record.released.exchange(true);
}

void release_private(ContextRecord& c) {
  if (c.pipeline) {
    c.pipeline->abandon();  // its objects go with the private context
    c.pipeline.reset();
  }
  c.hud.reset();  // no GL call: its objects go with the private context
  if (c.private_context) c.system->destroy_private(c);
  c.private_context = nullptr;
  c.private_gl = GladGLContext{};
  c.framebuffer.forget_private();
}

void forget_context(void* handle) {
  ContextRecord* c = find_context(handle);
  if (!c) return;
  c->destroyed = true;  // before the count is read: a thread unbinding it now sees this
  if (c->bound_threads == 0 && claim_release(*c)) {
    release_private(*c);
    remove_context(c);
  }
}

void make_current_record(ContextRecord* next) {
  ContextRecord* unbound = switch_current(next);
  if (unbound && claim_release(*unbound)) {
    release_private(*unbound);
    remove_context(unbound);
  }
}

}  // namespace hdrshim
