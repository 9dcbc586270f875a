// box2d_timers.cpp -- Box2D's profiling timers, switched off unless asked for.
//
// Box2D 2.4.1 times every phase of a step and every island (b2World::Step, b2World::Solve,
// b2Island::Solve) with b2Timer, for the b2Profile figures of b2World::GetProfile, which the core never
// reads. On Linux each b2Timer reset or reading is a gettimeofday call: about six for each body alone in
// its island, every step. Debian's libbox2d calls b2Timer's three members through its procedure linkage
// table, so the definitions below, in the library that loads it, are the ones its calls reach (ELF
// symbol interposition, as an allocator loaded with LD_PRELOAD replaces malloc). They read no clock
// unless tp_box2d_timers(1) asks for Box2D's timing back (tools/bench.py game measures its floor both
// ways). Where the dynamic linker does not interpose (macOS' two-level namespaces, a Box2D built with
// -Bsymbolic), Box2D keeps its own timers: only the speed differs, never a game.
#include <sys/time.h>

#include <atomic>

// Declared here first, exported: the library's other symbols are hidden by default (CMakeLists.txt).
#pragma GCC visibility push(default)
#include <box2d/b2_timer.h>
#pragma GCC visibility pop

#include "server.hpp"

namespace tp {
namespace {
std::atomic<bool> g_box2d_timers{false};
// While box2d_timers_interposed looks, the resets that reach the timers below (from any thread: each proves
// the interposition).
std::atomic<bool> g_probing{false};
std::atomic<uint64_t> g_probed_resets{0};
}  // namespace

void set_box2d_timers(bool on) { g_box2d_timers.store(on, std::memory_order_relaxed); }

bool box2d_timers_interposed() {
    b2World world(b2Vec2(0, 0));
    b2BodyDef def;
    def.type = b2_dynamicBody;
    world.CreateBody(&def);
    g_probed_resets.store(0);
    g_probing.store(true);
    world.Step(1.0f, 1, 1);   // b2World::Step starts its b2Timers
    g_probing.store(false);
    return g_probed_resets.load() != 0;
}

}  // namespace tp

b2Timer::b2Timer() { Reset(); }

void b2Timer::Reset() {
    if (tp::g_probing.load(std::memory_order_relaxed)) tp::g_probed_resets.fetch_add(1);
    m_start_sec = m_start_usec = 0;
    if (!tp::g_box2d_timers.load(std::memory_order_relaxed)) return;
    timeval now;
    gettimeofday(&now, nullptr);
    m_start_sec = (unsigned long long)now.tv_sec;
    m_start_usec = (unsigned long long)now.tv_usec;
}

// Milliseconds since the last reset (0 with the timers off).
float b2Timer::GetMilliseconds() const {
    if (!tp::g_box2d_timers.load(std::memory_order_relaxed) || (m_start_sec == 0 && m_start_usec == 0)) return 0.0f;
    timeval now;
    gettimeofday(&now, nullptr);
    const long long sec = (long long)now.tv_sec - (long long)m_start_sec;
    const long long usec = (long long)now.tv_usec - (long long)m_start_usec;
    return float(double(sec) * 1000.0 + double(usec) * 0.001);
}
