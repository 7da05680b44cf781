// Online mode allocates nothing per frame (STYLE.md): this test program counts every call of
// the global operator new while a stream runs.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/model/stylizer.h"
#include "core/model/stylizer_model.h"
#include "tests/core/model/network_fixture.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<std::size_t> g_bytes{0};  // bytes asked for, in all
}  // namespace

// Every form of the global operator new and delete is replaced, so that each allocation is
// freed by its own family: Catch allocates with the nothrow form, which a sanitizer would
// otherwise provide and then see freed by our delete (ASan: alloc-dealloc-mismatch). Not
// inlined: GCC would otherwise see malloc and free meet through the inlined operators and warn
// (-Wmismatched-new-delete) about the pair it sees, which is matched.
namespace {
void* counted_malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(size, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counted_malloc(size);
}
[[gnu::noinline]] void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted_malloc(size);
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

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

TEST_CASE("Stylizer::step allocates nothing through the neutral style either") {
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(test::tiny_model_path());
  REQUIRE(loaded.ok());
  Stylizer& s = **loaded;  // elderly 0, normal 1 (neutral), proud 2
  REQUIRE(s.prepare(test::walking_fixture(40), 0, 0).ok());
  const std::vector<float> raw(s.prepared_features().begin(), s.prepared_features().end());
  const int F = s.layout().frame_dim();
  const int T = static_cast<int>(raw.size()) / F;
  std::vector<float> out(raw.size());
  REQUIRE(s.reset(0, 0).ok());
  // An elderly stream to proud (through neutral), to neutral (one pass), to proud again (the
  // second stream restarts).
  const long before = g_allocations.load();
  bool all_ok = true;
  for (int f = 0; f < T; ++f) {
    const StyleControl control{f < T / 3 || f > 2 * T / 3 ? 2 : 1, 0.8f, -1, 0.0f};
    all_ok = all_ok && s.step(std::span(raw).subspan(static_cast<size_t>(f) * F, F), control,
                              std::span(out).subspan(static_cast<size_t>(f) * F, F))
                           .ok();
  }
  const long allocations = g_allocations.load() - before;
  CHECK(all_ok);
  CHECK(s.goes_via_neutral({2}));
  CHECK(allocations == 0);
}

TEST_CASE("Without the branch cache, prepare allocates no per-branch buffer of the clip") {
  Result<std::unique_ptr<Stylizer>> loaded = Stylizer::load(test::tiny_model_path());
  REQUIRE(loaded.ok());
  Stylizer& s = **loaded;
  const Clip input = test::walking_fixture(400);
  REQUIRE(s.prepare(input, 1, 0).ok());
  // What the cache holds: every branch's output, branches x frames x latent floats.
  const size_t cache_bytes = static_cast<size_t>(s.model().num_branches()) *
                             s.prepared_num_frames() * s.model().file().network.latent_dim *
                             sizeof(float);
  size_t bytes[2] = {};
  for (bool cache : {true, false}) {
    StylizeOptions options = s.options();
    options.cache_branches = cache;
    s.set_options(options);
    s.release_prepared();
    const size_t before = g_bytes.load();
    REQUIRE(s.prepare(input, 1, 0).ok());
    bytes[cache ? 1 : 0] = g_bytes.load() - before;
  }
  INFO("prepare allocated " << bytes[1] << " bytes with the cache, " << bytes[0]
                            << " without; the cache is " << cache_bytes);
  CHECK(bytes[0] + cache_bytes <= bytes[1]);
}
