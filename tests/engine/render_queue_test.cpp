// The render pool's queue policy as logic: lanes, per-client fairness, stepping aside, and what a
// worker does with a task it takes, with fake tasks and explicit times (no GL, no sleeps).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "atelier/service/render_queue.hpp"

namespace atelier::engine {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// A fake render: `name` in the job's model field says which one came out.
QueuedRender render(const std::string& client, const std::string& name) {
  QueuedRender r;
  r.task.client = client;
  r.task.job.model = name;
  return r;
}

std::vector<std::string> drain(RenderQueue& q) {
  std::vector<std::string> order;
  while (auto r = q.takeNext()) order.push_back(r->task.job.model);
  return order;
}

TEST(RenderQueue, CheapRendersGoFirstButEveryFifthPickIsHeavyWhileHeavyOnesWait) {
  RenderQueue q(64);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(q.push(render("a", "h" + std::to_string(i)), false));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(q.push(render("a", "c" + std::to_string(i)), true));
  EXPECT_EQ(drain(q), (std::vector<std::string>{"c0", "c1", "c2", "c3", "h0", "c4", "c5", "c6",
                                                "c7", "h1", "c8", "c9", "h2"}));
}

TEST(RenderQueue, TheClientServedLongestAgoGoesFirstSoOnesBurstPushesNoOneBack) {
  RenderQueue q(64);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(q.push(render("burst", "b" + std::to_string(i)), true));
  ASSERT_TRUE(q.push(render("other", "o0"), true));
  ASSERT_TRUE(q.push(render("other", "o1"), true));
  // b0 (oldest), then the never-served client, then alternating by who was served longest ago.
  EXPECT_EQ(drain(q), (std::vector<std::string>{"b0", "o0", "b1", "o1", "b2", "b3"}));
}

TEST(RenderQueue, IsBoundedButTakesBackARenderThatSteppedAside) {
  RenderQueue q(1);
  EXPECT_TRUE(q.push(render("a", "1"), false));
  QueuedRender refused = render("a", "2");
  EXPECT_FALSE(q.push(std::move(refused), true));
  // Refused: left to the caller, not moved from (push takes an rvalue reference).
  EXPECT_EQ(refused.task.job.model, "2");  // NOLINT(bugprone-use-after-move)
  std::optional<QueuedRender> heavy = q.takeNext();
  ASSERT_TRUE(heavy);
  ASSERT_TRUE(q.push(render("a", "2"), false));  // the queue is full again
  // A heavy render that waited for frame memory and stepped aside goes back to the head of
  // its lane, over the capacity: it was admitted once.
  q.pushFrontHeavy(std::move(*heavy));
  EXPECT_EQ(q.size(), 2u);
  EXPECT_FALSE(q.push(render("a", "3"), false));
  EXPECT_EQ(drain(q), (std::vector<std::string>{"1", "2"}));
}

TEST(RenderQueue, ForgetsClientsWithNothingQueuedOnceThereAreMany) {
  RenderQueue q(2);
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(q.push(render("client" + std::to_string(i), "x"), true));
    ASSERT_TRUE(q.takeNext());
  }
  EXPECT_LE(q.clientsRemembered(), 4 * q.capacity());
}

TEST(StartDecision, ATaskIsRenderedOnlyWhenWantedAndInTime) {
  const Clock::time_point now = Clock::now();
  RenderTask task;
  task.deadline = now + 1s;
  EXPECT_EQ(decideStart(task, now, Clock::time_point::max(), std::nullopt), StartDecision::kRender);
  EXPECT_EQ(decideStart(task, now, Clock::time_point::max(), 999.0), StartDecision::kRender);
  // What such a job takes here is longer than what is left: not started.
  EXPECT_EQ(decideStart(task, now, Clock::time_point::max(), 1001.0), StartDecision::kTooLate);
  EXPECT_EQ(decideStart(task, now + 2s, Clock::time_point::max(), std::nullopt),
            StartDecision::kTimedOut);
  // The shutdown's grace is over: whatever else holds.
  EXPECT_EQ(decideStart(task, now, now, std::nullopt), StartDecision::kShuttingDown);

  auto gone = std::make_shared<std::atomic<bool>>(true);
  task.clientGone = gone;
  EXPECT_EQ(decideStart(task, now, Clock::time_point::max(), std::nullopt),
            StartDecision::kAbandoned);
  task.clientGone.reset();
  task.superseded = gone;
  EXPECT_EQ(decideStart(task, now + 2s, Clock::time_point::max(), std::nullopt),
            StartDecision::kSuperseded);
}

TEST(StartDecision, EachReasonIsTheOutcomeItsAnswerIsMadeFrom) {
  EXPECT_TRUE(notStarted(StartDecision::kShuttingDown).shuttingDown);
  EXPECT_TRUE(notStarted(StartDecision::kTimedOut).timedOut);
  EXPECT_TRUE(notStarted(StartDecision::kTooLate).tooLate);
  const RenderOutcome abandoned = notStarted(StartDecision::kAbandoned);
  EXPECT_TRUE(abandoned.abandoned);
  EXPECT_FALSE(abandoned.superseded);
  const RenderOutcome superseded = notStarted(StartDecision::kSuperseded);
  EXPECT_TRUE(superseded.abandoned);
  EXPECT_TRUE(superseded.superseded);
  const RenderOutcome render = notStarted(StartDecision::kRender);
  EXPECT_FALSE(render.shuttingDown || render.timedOut || render.tooLate || render.abandoned);
}

}  // namespace
}  // namespace atelier::engine
