// Online mode allocates nothing per frame (STYLE.md): this test program counts every call of
// the global operator new while a stream runs.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/model/stylizer.h"
#include "tests/core/model/network_fixture.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace styleerd;

TEST_CASE("Stylizer::step allocates nothing, with every branch or the active ones only") {
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(test::tiny_model_path());
  REQUIRE(loaded.ok());
  Stylizer& s = **loaded;
  REQUIRE(s.prepare(test::walking_fixture(40), 1, 0).ok());
  const std::vector<float> raw(s.prepared_features().begin(), s.prepared_features().end());
  const int F = s.layout().frame_dim();
  const int T = static_cast<int>(raw.size()) / F;
  std::vector<float> out(raw.size());
  for (bool active_only : {false, true}) {
    s.set_options({.foot_lock = true, .online_active_branches_only = active_only});
    REQUIRE(s.reset(1, 0).ok());
    // The style switches halfway, so inactive branches restart in the measured frames.
    const long before = g_allocations.load();
    bool all_ok = true;
    for (int f = 0; f < T; ++f) {
      const StyleControl control{f < T / 2 ? 0 : 2, 0.8f, -1, 0.0f};
      all_ok = all_ok && s.step(std::span(raw).subspan(static_cast<size_t>(f) * F, F), control,
                                std::span(out).subspan(static_cast<size_t>(f) * F, F))
                             .ok();
    }
    const long allocations = g_allocations.load() - before;
    INFO("active branches only: " << active_only);
    CHECK(all_ok);
    CHECK(allocations == 0);
  }
}
