// Writing and reading recordings: counts, gaps, splits, a SIGKILL mid-recording, bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

#include "wmr/telemetry/reader.hpp"
#include "wmr/telemetry/writer.hpp"

namespace wmr::telemetry {
namespace {

namespace fs = std::filesystem;

class RecordingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wmr_telemetry_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

bus::Pose pose(std::uint32_t k) {
  bus::Pose p;
  p.robot = "mario";
  p.seq = k;
  p.stamp_ns = static_cast<std::int64_t>(k) * 50'000'000;
  p.x = 0.001 * k;
  p.y = std::sin(0.01 * k);
  p.theta = 1.0 / (k + 1.0);
  return p;
}

TEST_F(RecordingTest, RowsEqualAppendedSamplesAndMetadataIsKept) {
  const fs::path file = dir_ / "run.db";
  {
    RecordingWriter w(file, {{"backend", "fastdds"}, {"period_s", "0.05"}});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "lockstep"));
    for (std::uint32_t k = 0; k < 500; ++k) w.append_message(id, 1000 + k, pose(k));
    w.set_metadata("task_file", "deploy/tasks/eight_matched.yaml");
    w.close();
    EXPECT_EQ(w.counters(id).samples, 500u);
    EXPECT_EQ(w.counters(id).seq_gaps, 0u);
  }
  const auto rec = Recording::open(file);
  EXPECT_EQ(rec.meta("format"), "wmr-recording/1");
  EXPECT_EQ(rec.meta("backend"), "fastdds");
  EXPECT_EQ(rec.meta("task_file"), "deploy/tasks/eight_matched.yaml");
  EXPECT_FALSE(rec.meta("start_time").empty());
  EXPECT_FALSE(rec.meta("end_time").empty());
  const auto& t = rec.topic("mario", "pose");
  EXPECT_EQ(t.samples, 500u);
  EXPECT_EQ(t.type, "wmr::msg::Pose");
  EXPECT_EQ(t.qos, "lockstep");
  const auto poses = rec.read<bus::Pose>("mario", "pose");
  ASSERT_EQ(poses.size(), 500u);
  for (std::uint32_t k = 0; k < 500; ++k) {
    EXPECT_EQ(poses[k].msg, pose(k));
    EXPECT_EQ(poses[k].recv_ns, 1000 + k);
  }
  EXPECT_TRUE(rec.gaps().empty());
}

TEST_F(RecordingTest, GapCountingFindsADroppedSample) {
  const fs::path file = dir_ / "gaps.db";
  {
    RecordingWriter w(file, {});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k : {0u, 1u, 2u, 4u, 5u, 9u, 9u, 10u}) w.append_message(id, k, pose(k));
    const auto c = w.counters(id);
    EXPECT_EQ(c.samples, 8u);
    EXPECT_EQ(c.seq_gaps, 4u);  // 3, and 6..8
    EXPECT_EQ(c.out_of_order, 1u);
  }
  const auto rec = Recording::open(file);
  EXPECT_EQ(rec.topic("mario", "pose").seq_gaps, 4u);
  EXPECT_EQ(rec.topic("mario", "pose").out_of_order, 1u);
  const auto gaps = rec.gaps();
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].table, "mario/pose");
  EXPECT_EQ(gaps[0].after_seq, 2u);
  EXPECT_EQ(gaps[0].next_seq, 4u);
  EXPECT_EQ(gaps[0].missing, 1u);
  EXPECT_EQ(gaps[1].after_seq, 5u);
  EXPECT_EQ(gaps[1].missing, 3u);
}

TEST_F(RecordingTest, SplitsBySizeAndReadsThePartsInOrder) {
  const fs::path file = dir_ / "long.db";
  WriterOptions o;
  o.split_bytes = 64 * 1024;
  o.commit_period_s = 0.05;
  std::size_t parts = 0;
  {
    RecordingWriter w(file, {{"mode", "realtime"}}, o);
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 0; k < 6000; ++k) {
      w.append_message(id, k, pose(k));
      if (k % 500 == 499) w.flush();
    }
    w.close();
    parts = w.parts().size();
  }
  ASSERT_GE(parts, 3u);
  for (std::size_t i = 0; i < parts; ++i) {
    const fs::path p = part_path(file, i);
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_LT(fs::file_size(p), 2 * 64 * 1024 + 64 * 1024) << p;  // bounded
  }
  EXPECT_EQ(part_path(file, 2).filename(), "long.2.db");
  const auto rec = Recording::open(file);
  EXPECT_EQ(rec.parts().size(), parts);
  EXPECT_EQ(rec.topic("mario", "pose").samples, 6000u);
  const auto poses = rec.read<bus::Pose>("mario", "pose");
  ASSERT_EQ(poses.size(), 6000u);
  for (std::uint32_t k = 0; k < 6000; ++k) ASSERT_EQ(poses[k].msg.seq, k);
  // Each part stands on its own.
  const auto second = Recording::open(part_path(file, parts - 1));
  EXPECT_EQ(second.meta("part"), std::to_string(parts - 1));
  EXPECT_EQ(second.meta("mode"), "realtime");
  EXPECT_GT(second.topic("mario", "pose").samples, 0u);
}

// Topics registered while a commit is under way (the recorder discovers robots while writing):
// the commit must not index its per-topic counts with a newer, larger topic list (a
// heap-buffer-overflow, seen by AddressSanitizer), and every sample and topic must arrive.
TEST_F(RecordingTest, TopicsAddedWhileCommittingAreAllRecorded) {
  const fs::path file = dir_ / "race.db";
  constexpr std::size_t kTopics = 300;
  constexpr std::uint32_t kPerTopic = 20;
  WriterOptions o;
  o.commit_period_s = 0.001;
  {
    RecordingWriter w(file, {}, o);
    const auto first = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    std::atomic<std::size_t> registered{1};
    std::thread adder([&] {
      for (std::size_t i = 1; i < kTopics; ++i) {
        const auto id =
            w.add_topic(topic_spec<bus::Pose>("r" + std::to_string(i), "pose", "state"));
        for (std::uint32_t k = 0; k < kPerTopic; ++k) w.append_message(id, k, pose(k));
        registered.store(i + 1);
      }
    });
    std::uint32_t k = 0;
    while (registered.load() < kTopics) {
      for (int j = 0; j < 200; ++j, ++k) w.append_message(first, k, pose(k));
      w.flush();  // commits on this thread too, with its own batch
    }
    adder.join();
    w.close();
    EXPECT_EQ(w.counters(first).samples, k);
    EXPECT_EQ(w.counters(first).seq_gaps, 0u);
    const auto rec = Recording::open(file);
    ASSERT_EQ(rec.topics().size(), kTopics);
    EXPECT_EQ(rec.topic("mario", "pose").samples, k);
    for (std::size_t i = 1; i < kTopics; ++i) {
      const std::string robot = "r" + std::to_string(i);
      EXPECT_EQ(rec.topic(robot, "pose").samples, kPerTopic) << robot;
      EXPECT_EQ(rec.read<bus::Pose>(robot, "pose").size(), kPerTopic) << robot;
    }
  }
}

TEST_F(RecordingTest, SplitsByDuration) {
  const fs::path file = dir_ / "timed.db";
  WriterOptions o;
  o.split_s = 0.15;
  o.commit_period_s = 0.05;
  RecordingWriter w(file, {}, o);
  const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
  for (std::uint32_t k = 0; k < 50; ++k) {
    w.append_message(id, k, pose(k));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  w.close();
  EXPECT_GE(w.parts().size(), 2u);
  EXPECT_EQ(Recording::open(file).read<bus::Pose>("mario", "pose").size(), 50u);
}

TEST_F(RecordingTest, SigkillLosesAtMostOneCommitPeriod) {
  // The promise (docs/RELIABILITY.md): a SIGKILL loses at most the samples of the last commit
  // period (200 ms) and of the commit under way (50 ms allowed: a loaded machine wakes it late).
  const fs::path file = dir_ / "killed.db";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child records forever (1 kHz), stamping each sample with the time it was appended.
    RecordingWriter w(file, {{"mode", "realtime"}});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 0;; ++k) {
      w.append_message(id, now_ns(), pose(k));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1530));
  const std::int64_t killed_at = now_ns();
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto rec = Recording::open(file);  // no repair step
  EXPECT_EQ(rec.meta("end_time"), "");     // it did not end cleanly
  const auto poses = rec.read<bus::Pose>("mario", "pose");
  ASSERT_GT(poses.size(), 100u);
  EXPECT_GE(poses.back().recv_ns, killed_at - 250'000'000)
      << "lost " << static_cast<double>(killed_at - poses.back().recv_ns) / 1e6
      << " ms, more than one commit period";
  for (std::size_t k = 0; k < poses.size(); ++k) ASSERT_EQ(poses[k].msg.seq, k);
}

TEST_F(RecordingTest, ARestartedRecorderContinuesInANewPartAfterTheKilledOne) {
  const fs::path file = dir_ / "restarted.db";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the first life: 50 samples committed, then killed mid-recording
    WriterOptions first;
    first.run_id = "host-1-2";
    RecordingWriter w(file, {{"mode", "realtime"}}, first);
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 0; k < 50; ++k) w.append_message(id, k, pose(k));
    w.flush();
    ::kill(::getpid(), SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  WriterOptions plain;
  EXPECT_THROW(RecordingWriter(file, {}, plain), RecordingError);  // never overwritten
  WriterOptions other;
  other.continue_existing = true;
  other.run_id = "host-9-9";
  EXPECT_THROW(RecordingWriter(file, {}, other), RecordingError);  // another run's: refused
  WriterOptions o;
  o.continue_existing = true;
  o.run_id = "host-1-2";
  for (std::uint32_t life = 1; life <= 2; ++life) {  // two more lives, each in a new part
    RecordingWriter w(file, {{"mode", "realtime"}}, o);
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 50 * life; k < 50 * (life + 1); ++k) w.append_message(id, k, pose(k));
    w.close();
    EXPECT_EQ(w.parts().back(), part_path(file, life));
  }
  const auto rec = Recording::open(file);
  EXPECT_EQ(rec.parts().size(), 3u);
  const auto poses = rec.read<bus::Pose>("mario", "pose");
  ASSERT_EQ(poses.size(), 150u);
  for (std::uint32_t k = 0; k < 150; ++k) ASSERT_EQ(poses[k].msg.seq, k);
}

TEST_F(RecordingTest, ARestartedRecorderDoesNotAppendToAFinishedRecording) {
  const fs::path file = dir_ / "finished.db";
  {
    RecordingWriter w(file, {});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    w.append_message(id, 1, pose(0));
  }  // closed cleanly: end_time is set
  WriterOptions o;
  o.continue_existing = true;
  try {
    RecordingWriter w(file, {}, o);
    FAIL() << "a finished recording was continued";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("ended cleanly"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(part_path(file, 1)));
  EXPECT_EQ(Recording::open(file).parts().size(), 1u);
}

/// A file-size limit for this process (RLIMIT_FSIZE, with SIGXFSZ ignored so that a write past
/// it fails with EFBIG, as on a full disk) while it lives.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    set(bytes);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  void set(rlim_t bytes) const {
    rlimit r = old_;
    r.rlim_cur = std::min(bytes, old_.rlim_max);
    ::setrlimit(RLIMIT_FSIZE, &r);
  }
  void lift() const { ::setrlimit(RLIMIT_FSIZE, &old_); }

 private:
  rlimit old_{};
  sighandler_t old_handler_{};
};

/// Polls until `ok` holds (true) or 5 s passed (false).
template <class F>
bool eventually(F ok) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!ok()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST_F(RecordingTest, AFullDiskIsAnErrorNamingTheFileAndNothingIsLostWhenItRecovers) {
  const fs::path file = dir_ / "full.db";
  FileSizeLimit limit(256 * 1024);
  WriterOptions o;
  o.commit_period_s = 0.02;
  RecordingWriter w(file, {}, o);
  const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
  std::uint32_t k = 0;
  // Until the disk is "full": the writer keeps the samples and says what failed.
  ASSERT_TRUE(eventually([&] {
    for (int i = 0; i < 50; ++i) w.append_message(id, now_ns(), pose(k++));
    return w.health().failing;
  }));
  const WriterHealth failed = w.health();
  EXPECT_NE(failed.error.find(file.string()), std::string::npos) << failed.error;
  // A write past RLIMIT_FSIZE: SQLite says "disk I/O error" (a full disk: "database or disk is
  // full"); both name the file and say what to look at.
  EXPECT_NE(failed.error.find("the disk is full, at a file-size limit, or failing"),
            std::string::npos)
      << failed.error;
  EXPECT_GT(failed.held, 0u);
  EXPECT_EQ(failed.dropped, 0u);
  // What was committed stays readable while the writer fails.
  EXPECT_GT(Recording::open(file).read<bus::Pose>("mario", "pose").size(), 0u);
  for (int i = 0; i < 100; ++i) w.append_message(id, now_ns(), pose(k++));
  // Space again: the held samples go in with the next commit.
  limit.lift();
  ASSERT_TRUE(eventually([&] { return !w.health().failing && w.health().held == 0; }));
  w.close();
  EXPECT_GE(w.health().errors, 1u);
  const auto poses = Recording::open(file).read<bus::Pose>("mario", "pose");
  ASSERT_EQ(poses.size(), k);
  for (std::uint32_t i = 0; i < k; ++i) ASSERT_EQ(poses[i].msg.seq, i);
}

TEST_F(RecordingTest, WhileTheDiskStaysFullSamplesBeyondTheBoundAreDroppedAndCounted) {
  const fs::path file = dir_ / "bounded.db";
  WriterOptions o;
  o.commit_period_s = 0.02;
  o.max_pending = 500;
  RecordingWriter w(file, {}, o);
  const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
  w.flush();  // the table is in
  FileSizeLimit limit(64 * 1024);
  std::uint32_t k = 0;
  ASSERT_TRUE(eventually([&] {
    for (int i = 0; i < 50; ++i) w.append_message(id, now_ns(), pose(k++));
    return w.health().failing;
  }));
  for (int i = 0; i < 2000; ++i) w.append_message(id, now_ns(), pose(k++));
  const WriterHealth h = w.health();
  EXPECT_LE(h.held, 500u);
  EXPECT_GE(h.dropped, 1500u);
  EXPECT_EQ(w.counters(id).dropped, h.dropped);
  EXPECT_EQ(w.counters(id).samples + w.counters(id).dropped, k);
  EXPECT_THROW(w.close(), RecordingError);  // the last commit fails too: said, and closed
  EXPECT_NO_THROW(Recording::open(file));   // what was committed is readable
}

TEST_F(RecordingTest, AnExistingSplitTargetIsNamedAndTheRecordingGoesOnInTheCurrentPart) {
  const fs::path file = dir_ / "split.db";
  const fs::path taken = part_path(file, 1);
  {
    std::ofstream f(taken);
    f << "someone else's file";
  }
  WriterOptions o;
  o.commit_period_s = 0.02;
  o.split_bytes = 64 * 1024;
  RecordingWriter w(file, {}, o);
  const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
  std::uint32_t k = 0;
  ASSERT_TRUE(eventually([&] {
    for (int i = 0; i < 50; ++i) w.append_message(id, now_ns(), pose(k++));
    return w.health().errors > 0;
  }));
  for (int i = 0; i < 100; ++i) w.append_message(id, now_ns(), pose(k++));
  w.close();
  const std::string error = w.health().error;
  EXPECT_NE(error.find(taken.string() + " already exists"), std::string::npos) << error;
  EXPECT_NE(error.find("goes on in " + file.string()), std::string::npos) << error;
  EXPECT_EQ(w.parts().size(), 1u);
  std::ifstream f(taken);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}), "someone else's file");
  EXPECT_EQ(Recording::open(file).read<bus::Pose>("mario", "pose").size(), k);
}

TEST_F(RecordingTest, AFileLockedByAnotherProcessIsAnErrorAndTheSamplesWaitForTheLock) {
  const fs::path file = dir_ / "locked.db";
  WriterOptions o;
  o.commit_period_s = 0.02;
  RecordingWriter w(file, {}, o);
  const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
  w.flush();
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  std::uint32_t k = 0;
  ASSERT_TRUE(eventually([&] {
    for (int i = 0; i < 10; ++i) w.append_message(id, now_ns(), pose(k++));
    return w.health().failing;
  }));
  const std::string error = w.health().error;
  EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  EXPECT_NE(error.find("another process holds a lock on it"), std::string::npos) << error;
  sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  ASSERT_TRUE(eventually([&] { return !w.health().failing && w.health().held == 0; }));
  w.close();
  EXPECT_EQ(Recording::open(file).read<bus::Pose>("mario", "pose").size(), k);
}

TEST_F(RecordingTest, ACraftedNextPartIsRefusedByName) {
  const fs::path file = dir_ / "crafted.db";
  {
    RecordingWriter w(file, {});
    w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
  }
  for (const std::string next : {"../elsewhere.db", "crafted.db", "missing.1.db"}) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    const std::string sql = "UPDATE metadata SET value = '" + next + "' WHERE key = 'next_part'";
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    try {
      (void)Recording::open(file);
      ADD_FAILURE() << "next_part '" << next << "' was followed";
    } catch (const RecordingError& e) {
      EXPECT_NE(std::string(e.what()).find(next == "missing.1.db" ? "is missing" : next),
                std::string::npos)
          << e.what();
    }
  }
}

TEST_F(RecordingTest, BadInputIsNamed) {
  auto expect_error = [](const fs::path& p, const std::string& part) {
    try {
      (void)Recording::open(p);
      ADD_FAILURE() << p << " opened";
    } catch (const RecordingError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    }
  };
  expect_error(dir_ / "missing.db", "no such recording");
  { std::ofstream(dir_ / "text.db") << "time,x,y\n0,1,2\n"; }
  expect_error(dir_ / "text.db", "not an SQLite file");
  {
    RecordingWriter w(dir_ / "good.db", {});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 0; k < 3000; ++k) w.append_message(id, k, pose(k));
  }
  const auto good = Recording::open(dir_ / "good.db");
  try {
    (void)good.read<bus::Pose>("mario", "odometry");
    ADD_FAILURE() << "an unknown topic must be refused";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("no topic mario/odometry; recorded: mario/pose"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)good.read<bus::GroundTruth>("mario", "pose"), RecordingError);
  fs::copy_file(dir_ / "good.db", dir_ / "truncated.db");
  fs::resize_file(dir_ / "truncated.db", fs::file_size(dir_ / "good.db") / 2);
  expect_error(dir_ / "truncated.db", "truncated");
  try {
    RecordingWriter again(dir_ / "good.db", {});
    ADD_FAILURE() << "an existing recording must not be overwritten";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
  WriterOptions bad;
  bad.commit_period_s = std::nan("");
  EXPECT_THROW(RecordingWriter(dir_ / "x.db", {}, bad), std::invalid_argument);
}

TEST_F(RecordingTest, ExportsCsvPerTopic) {
  const fs::path file = dir_ / "e.db";
  {
    RecordingWriter w(file, {{"profile", "ideal"}});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 0; k < 3; ++k) w.append_message(id, 10 + k, pose(k));
  }
  const auto files = export_csv(Recording::open(file), dir_ / "csv");
  ASSERT_EQ(files.size(), 2u);
  std::ifstream f(dir_ / "csv" / "mario" / "pose.csv");
  std::string header, row0;
  std::getline(f, header);
  std::getline(f, row0);
  EXPECT_EQ(header, "recv_ns,robot,seq,stamp_ns,x,y,theta,v,omega");
  EXPECT_EQ(row0, "10,mario,0,0,0,0,1,0,0");
  EXPECT_THROW(export_csv(Recording::open(file), dir_ / "csv2", {"mario/wheels"}), RecordingError);
}

// Found by fuzz_recording: a crafted `samples` count (the topics table) reached vector::reserve
// (length_error escaped the reader). The count is a hint now; the rows are what is read.
TEST_F(RecordingTest, ACraftedSampleCountIsNotTrustedAsASize) {
  const fs::path file = dir_ / "count.db";
  {
    RecordingWriter w(file, {});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    for (std::uint32_t k = 0; k < 3; ++k) w.append_message(id, 10 + k, pose(k));
  }
  for (const char* count : {"9223372036854775807", "-1", "1000000000000"}) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    const std::string sql = std::string("UPDATE topics SET samples = ") + count;
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    std::vector<Stamped<bus::Pose>> rows;
    ASSERT_NO_THROW(rows = Recording::open(file).read<bus::Pose>("mario", "pose")) << count;
    EXPECT_EQ(rows.size(), 3u) << count;
  }
}

// A crafted recording whose topic row names a robot or topic that is a path: the export refuses
// it, naming the bad name and what is expected, and writes nothing at all.
TEST_F(RecordingTest, ExportRefusesRobotAndTopicNamesThatArePaths) {
  const fs::path file = dir_ / "evil.db";
  {
    RecordingWriter w(file, {});
    const auto id = w.add_topic(topic_spec<bus::Pose>("mario", "pose", "state"));
    w.append_message(id, 1, pose(1));
  }
  const fs::path outside = dir_ / "outside";
  const fs::path absolute = dir_ / "abs";
  struct Case {
    std::string robot, topic, bad;
  };
  const std::vector<Case> cases{
      {"../outside", "pose", "robot name '../outside'"},
      {absolute.string(), "pose", "robot name '" + absolute.string() + "'"},
      {"mario", "../../outside/pose", "topic name '../../outside/pose'"},
      {"mario", "wheels", "topic name 'wheels'"},
      {std::string(33, 'a'), "pose", "robot name '" + std::string(33, 'a') + "'"},
  };
  for (const auto& c : cases) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE topics SET robot = ?, topic = ?", -1, &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(st, 1, c.robot.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, c.topic.c_str(), -1, SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
    sqlite3_close(db);

    const fs::path out = dir_ / "csv";
    try {
      export_csv(Recording::open(file), out);
      ADD_FAILURE() << c.robot << "/" << c.topic << " was exported";
    } catch (const RecordingError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.bad), std::string::npos) << what;
      EXPECT_NE(what.find("expected"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(out)) << c.robot << "/" << c.topic;  // not even metadata.csv
    EXPECT_FALSE(fs::exists(outside)) << c.robot << "/" << c.topic;
    EXPECT_FALSE(fs::exists(absolute)) << c.robot << "/" << c.topic;
    fs::remove_all(out);
    fs::remove_all(outside);
    fs::remove_all(absolute);
  }
}

TEST_F(RecordingTest, RobotStatusRoundTripsThroughTheFileAndExports) {
  const fs::path file = dir_ / "s.db";
  bus::RobotStatus s;
  s.robot = "mario";
  s.driver = "emulator";
  s.frames_rx = 6'000'000'000ULL;           // above 2^32
  s.link_downs = 0x8000'0000'0000'0001ULL;  // above 2^63: a negative INTEGER in SQLite
  {
    RecordingWriter w(file, {});
    const auto id = w.add_topic(topic_spec<bus::RobotStatus>("mario", "robot_status", "command"));
    for (std::uint32_t k = 0; k < 3; ++k) {
      s.seq = k;
      s.period = 20 * k;
      s.link_state = k == 1 ? bus::kLinkDown : bus::kLinkUp;
      s.link_reason = k == 1 ? "/dev/ttyUSB0: gone" : "";
      w.append_message(id, 10 + k, s);
    }
  }
  const auto rec = Recording::open(file);
  const auto& t = rec.topic("mario", "robot_status");
  EXPECT_EQ(t.type, "wmr::msg::RobotStatus");
  EXPECT_EQ(t.samples, 3u);
  EXPECT_EQ(t.seq_gaps, 0u);
  const auto got = rec.read<bus::RobotStatus>("mario", "robot_status");
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[1].msg.link_state, bus::kLinkDown);
  EXPECT_EQ(got[1].msg.link_reason, "/dev/ttyUSB0: gone");
  EXPECT_EQ(got[2].msg.seq, 2u);
  EXPECT_EQ(got[2].msg.frames_rx, 6'000'000'000ULL);
  EXPECT_EQ(got[2].msg.link_downs, 0x8000'0000'0000'0001ULL);
  export_csv(rec, dir_ / "csv");
  std::ifstream f(dir_ / "csv" / "mario" / "robot_status.csv");
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("recv_ns,robot,seq,stamp_ns,period,driver,device,link_state,link_reason,"
                         "accepted,",
                         0),
            0u)
      << header;
  EXPECT_TRUE(header.ends_with(",superseded,link_downs,reconnects")) << header;
}

}  // namespace
}  // namespace wmr::telemetry
