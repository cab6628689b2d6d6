// The serial wheel driver (serial_driver.hpp) against a scripted board on the master end of a
// pseudo-terminal: reports and increments, refusal of bad input, commands, link supervision,
// reconnection through a symlink.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "temp_dir.hpp"
#include "wmr/link/serial_frame.hpp"
#include "wmr/robot/emulator.hpp"
#include "wmr/serial/serial_driver.hpp"
#include "wmr/serial/tty.hpp"

namespace wmr::serial {
namespace {

using link::CommandFrame;
using link::DecodeEvent;
using link::DecodeStatus;
using link::EncoderFrame;
using robot::LinkState;
using Bytes = std::vector<std::uint8_t>;

constexpr double kRadPerTick = 2.0 * std::numbers::pi / 16000.0;  // the supermario boards
constexpr double kTc = 0.005;
constexpr int kTimeoutMs = 2000;

using Clock = std::chrono::steady_clock;

EncoderFrame frame(std::uint8_t seq, std::uint16_t right, std::uint16_t left, std::uint8_t cycle) {
  EncoderFrame f;
  f.seq = seq;
  f.ticks_right = right;
  f.ticks_left = left;
  f.cycle = cycle;
  return f;
}

Bytes bytes_of(const link::EncodedFrame& e) {
  const auto v = e.view();
  return {v.begin(), v.end()};
}
Bytes bytes_of(const EncoderFrame& f) {
  return bytes_of(link::encode(f));
}
Bytes operator+(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// How many sync bytes `b` holds after its first byte (test data must not fake frames).
int inner_syncs(const Bytes& b) {
  int n = 0;
  for (std::size_t i = 1; i < b.size(); ++i) n += b[i] == link::kFrameSync ? 1 : 0;
  return n;
}

/// The board's end of a pty: writes encoder bytes, reads and decodes the driver's commands.
class Board {
 public:
  Board() : pty_(open_pty(4800)) {}
  ~Board() {
    hang_up();
    release_slave();
  }
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;

  [[nodiscard]] const std::string& path() const { return pty_.slave_path; }
  [[nodiscard]] int master_fd() const { return pty_.master_fd; }
  [[nodiscard]] int slave_fd() const { return pty_.slave_fd; }
  /// The slave kept open by open_pty(): closed once the driver has its own.
  void release_slave() {
    if (pty_.slave_fd >= 0) ::close(pty_.slave_fd);
    pty_.slave_fd = -1;
  }
  /// The board goes away (the driver's end hangs up).
  void hang_up() {
    if (pty_.master_fd >= 0) ::close(pty_.master_fd);
    pty_.master_fd = -1;
  }

  ::testing::AssertionResult send(const Bytes& bytes) {
    std::size_t off = 0;
    const auto deadline = Clock::now() + std::chrono::milliseconds(kTimeoutMs);
    while (off < bytes.size()) {
      const ssize_t n = ::write(pty_.master_fd, bytes.data() + off, bytes.size() - off);
      if (n > 0) {
        off += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EINTR) {
        return ::testing::AssertionFailure() << "write to the master: " << errno;
      }
      if (Clock::now() > deadline) return ::testing::AssertionFailure() << "master full";
      pollfd p{pty_.master_fd, POLLOUT, 0};
      (void)::poll(&p, 1, 50);
    }
    sent_ += bytes.size();
    return ::testing::AssertionSuccess();
  }
  ::testing::AssertionResult send(const EncoderFrame& f) { return send(bytes_of(f)); }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }

  /// Decodes what the driver wrote until `events` decoder events came (or the time-out).
  std::vector<DecodeEvent> receive(std::size_t events, int timeout_ms = kTimeoutMs) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (received_.size() < events && Clock::now() < deadline) {
      pollfd p{pty_.master_fd, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      (void)read_available();
    }
    std::vector<DecodeEvent> out;
    out.swap(received_);
    return out;
  }
  /// Reads whatever is there now (decoding it); returns the number of bytes.
  std::size_t read_available() {
    std::size_t total = 0;
    Bytes buf(4096);
    while (true) {
      const ssize_t n = ::read(pty_.master_fd, buf.data(), buf.size());
      if (n <= 0) return total;
      total += static_cast<std::size_t>(n);
      decoder_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)),
                    [&](const DecodeEvent& e) { received_.push_back(e); });
    }
  }
  [[nodiscard]] const link::DecoderStats& decoder_stats() const { return decoder_.stats(); }

 private:
  Pty pty_;
  std::uint64_t sent_ = 0;
  link::FrameDecoder decoder_;
  std::vector<DecodeEvent> received_;
};

using test::TempDir;

SerialDriverConfig config_for(const std::string& device) {
  SerialDriverConfig c;
  c.device = device;
  return c;
}

/// Pumps the driver at time `t` until it has read `bytes_rx` bytes in total (waiting on its fd).
::testing::AssertionResult pump_until_rx(SerialDriver& d, std::uint64_t bytes_rx, double t) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(kTimeoutMs);
  while (d.status().counters.bytes_rx < bytes_rx) {
    if (d.wait_fd() < 0) return ::testing::AssertionFailure() << "the driver closed its device";
    if (Clock::now() > deadline) {
      return ::testing::AssertionFailure()
             << "read " << d.status().counters.bytes_rx << " of " << bytes_rx << " bytes";
    }
    pollfd p{d.wait_fd(), POLLIN, 0};
    (void)::poll(&p, 1, 50);
    (void)d.poll_input(t);
  }
  return ::testing::AssertionSuccess();
}

/// The board sends `bytes`; the driver takes all of them at time `t`.
::testing::AssertionResult deliver(Board& b, SerialDriver& d, const Bytes& bytes, double t) {
  const std::uint64_t target = d.status().counters.bytes_rx + bytes.size();
  if (auto r = b.send(bytes); !r) return r;
  return pump_until_rx(d, target, t);
}
::testing::AssertionResult deliver(Board& b, SerialDriver& d, const EncoderFrame& f, double t) {
  return deliver(b, d, bytes_of(f), t);
}

/// Waits until `fd` reports a hang-up (or anything else), bounded.
void wait_for_event(int fd) {
  pollfd p{fd, POLLIN, 0};
  (void)::poll(&p, 1, kTimeoutMs);
}

class SerialDriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    driver_ = std::make_unique<SerialDriver>(config_for(board_.path()), 0.0);
    board_.release_slave();
  }
  [[nodiscard]] robot::LinkCounters counters() const { return driver_->status().counters; }

  Board board_;
  std::unique_ptr<SerialDriver> driver_;
};

// --- reports -------------------------------------------------------------------------------

TEST_F(SerialDriverTest, StartsUpWithTheDeviceOpen) {
  EXPECT_EQ(driver_->status().state, LinkState::kUp);
  EXPECT_EQ(driver_->status().reason, "");
  EXPECT_GE(driver_->wait_fd(), 0);
  EXPECT_EQ(driver_->name(), "serial");
  EXPECT_FALSE(driver_->read(0, 0.01).has_value());
}

TEST_F(SerialDriverTest, GoodFramesGiveReportsWithIncrementsAndBoardTime) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(7, 100, 200, 40), 0.10));
  const auto r0 = driver_->read(0, 0.11);
  ASSERT_TRUE(r0.has_value());
  EXPECT_EQ(r0->sample.seq, 0U);
  EXPECT_EQ(r0->sample.ticks_right, 100);
  EXPECT_EQ(r0->sample.ticks_left, 200);
  EXPECT_EQ(r0->sample.dphi_right_rad, 0.0);  // the first frame is the baseline
  EXPECT_EQ(r0->sample.dphi_left_rad, 0.0);
  EXPECT_DOUBLE_EQ(r0->sample.stamp_s, 0.10);  // board time starts at the first frame
  EXPECT_DOUBLE_EQ(r0->delivered_at_s, 0.10);
  EXPECT_FALSE(driver_->read(1, 0.12).has_value());  // nothing new

  ASSERT_TRUE(deliver(board_, *driver_, frame(8, 260, 150, 50), 0.16));
  const auto r1 = driver_->read(1, 0.17);
  ASSERT_TRUE(r1.has_value());
  EXPECT_EQ(r1->sample.seq, 1U);
  EXPECT_EQ(r1->sample.ticks_right, 260);
  EXPECT_EQ(r1->sample.ticks_left, 150);
  EXPECT_DOUBLE_EQ(r1->sample.dphi_right_rad, 160 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r1->sample.dphi_left_rad, -50 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r1->sample.stamp_s, 0.10 + 10 * kTc);  // from the cycle byte, not arrival
  EXPECT_DOUBLE_EQ(r1->delivered_at_s, 0.16);

  EXPECT_EQ(counters().frames_rx, 2U);
  EXPECT_EQ(counters().bytes_rx, 20U);
  EXPECT_EQ(counters().crc_errors + counters().bad_frames + counters().resyncs, 0U);
  EXPECT_EQ(counters().seq_gaps + counters().duplicates, 0U);
  EXPECT_EQ(driver_->status().state, LinkState::kUp);
}

TEST_F(SerialDriverTest, CountersWrapAt16BitsAndCycleAt8Bits) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(255, 65530, 3, 250), 0.0));
  ASSERT_TRUE(driver_->read(0, 0.0).has_value());
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 4, 65533, 4), 0.05));
  const auto r = driver_->read(1, 0.05);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 10 * kRadPerTick);  // 65530 → 4: +10
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, -6 * kRadPerTick);   // 3 → 65533: −6
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 10 * kTc);                 // cycle 250 → 4: 10 T_c
  EXPECT_EQ(counters().seq_gaps, 0U);                            // seq 255 → 0 is the next one
}

TEST_F(SerialDriverTest, SeveralFramesBetweenReadsGiveTheNewestWithAllTheMotion) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(1, 1000, 1000, 0), 0.0));
  ASSERT_TRUE(driver_->read(0, 0.0).has_value());
  // Three frames of +20000 ticks each: 60000 in all, more than one 16-bit difference can hold.
  const Bytes three = bytes_of(frame(2, 21000, 65000, 10)) + bytes_of(frame(3, 41000, 63000, 20)) +
                      bytes_of(frame(4, 61000, 61000, 30));
  ASSERT_TRUE(deliver(board_, *driver_, three, 0.2));
  EXPECT_TRUE(driver_->poll_input(0.2));
  const auto r = driver_->read(1, 0.25);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.seq, 3U);  // the fourth accepted frame
  EXPECT_EQ(r->sample.ticks_right, 61000);
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 60000 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, (61000 - 1000 - 65536) * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 30 * kTc);
  EXPECT_FALSE(driver_->poll_input(0.25));

  // The next report counts from the one returned, not from an older frame.
  ASSERT_TRUE(deliver(board_, *driver_, frame(5, 61005, 61003, 40), 0.3));
  const auto r2 = driver_->read(2, 0.3);
  ASSERT_TRUE(r2.has_value());
  EXPECT_DOUBLE_EQ(r2->sample.dphi_right_rad, 5 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r2->sample.dphi_left_rad, 3 * kRadPerTick);
  EXPECT_EQ(counters().frames_rx, 5U);
}

TEST_F(SerialDriverTest, PollInputSaysWhetherAReportWaits) {
  EXPECT_FALSE(driver_->poll_input(0.0));
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 1, 1, 0), 0.01));
  EXPECT_TRUE(driver_->poll_input(0.02));
  driver_->finish_period(0.03);  // pumps, does not consume
  EXPECT_TRUE(driver_->read(0, 0.04).has_value());
  EXPECT_FALSE(driver_->poll_input(0.05));
}

// --- refused input -------------------------------------------------------------------------

TEST_F(SerialDriverTest, GarbledFrameIsRefusedAndTheNextOneIsUsed) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 500, 600, 0), 0.0));
  ASSERT_TRUE(driver_->read(0, 0.0).has_value());
  Bytes garbled = bytes_of(frame(1, 900, 900, 10));
  garbled[4] ^= 0x01;  // one bit of the right counter
  ASSERT_EQ(inner_syncs(garbled), 0);
  ASSERT_TRUE(deliver(board_, *driver_, garbled, 0.05));
  EXPECT_EQ(counters().crc_errors, 1U);
  EXPECT_EQ(counters().resyncs, 9U);  // the candidate's other bytes, searched for a sync byte
  EXPECT_FALSE(driver_->read(1, 0.05).has_value());

  ASSERT_TRUE(deliver(board_, *driver_, frame(2, 1000, 1100, 20), 0.1));
  const auto r = driver_->read(2, 0.1);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 500 * kRadPerTick);  // from the last good frame
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, 500 * kRadPerTick);
  EXPECT_EQ(counters().seq_gaps, 1U);  // seq 1 never arrived whole
  EXPECT_EQ(counters().bad_frames, 0U);
  EXPECT_EQ(counters().frames_rx, 2U);
}

TEST_F(SerialDriverTest, WrongCrcIsACrcError) {
  Bytes bad = bytes_of(frame(0, 10, 20, 0));
  bad[9] = static_cast<std::uint8_t>(bad[9] + 1);
  if (bad[9] == link::kFrameSync) ++bad[9];
  ASSERT_EQ(inner_syncs(bad), 0);
  ASSERT_TRUE(deliver(board_, *driver_, bad + bytes_of(frame(1, 30, 40, 10)), 0.0));
  EXPECT_EQ(counters().crc_errors, 1U);
  EXPECT_EQ(counters().bad_frames, 0U);
  const auto r = driver_->read(0, 0.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.ticks_right, 30);
  EXPECT_EQ(counters().frames_rx, 1U);
}

TEST_F(SerialDriverTest, TruncatedFrameIsRefusedAndTheFrameAfterItFound) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 100, 100, 0), 0.0));
  ASSERT_TRUE(driver_->read(0, 0.0).has_value());
  Bytes cut = bytes_of(frame(1, 200, 200, 10));
  cut.resize(6);  // the rest never came
  ASSERT_EQ(inner_syncs(cut), 0);
  const Bytes next = bytes_of(frame(2, 300, 350, 20));
  ASSERT_TRUE(deliver(board_, *driver_, cut + next, 0.1));
  EXPECT_EQ(counters().crc_errors, 1U);  // it took the next frame's first bytes as its own
  EXPECT_EQ(counters().resyncs, 5U);
  const auto r = driver_->read(1, 0.1);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.ticks_left, 350);
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 200 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, 250 * kRadPerTick);
  EXPECT_EQ(counters().seq_gaps, 1U);
}

TEST_F(SerialDriverTest, DuplicatedFrameIsRefused) {
  const Bytes f0 = bytes_of(frame(3, 100, 100, 0));
  ASSERT_TRUE(deliver(board_, *driver_, f0, 0.0));
  ASSERT_TRUE(driver_->read(0, 0.0).has_value());
  ASSERT_TRUE(deliver(board_, *driver_, f0, 0.05));
  EXPECT_EQ(counters().duplicates, 1U);
  EXPECT_FALSE(driver_->read(1, 0.05).has_value());
  // A repeat with other content is refused too: the seq decides.
  ASSERT_TRUE(deliver(board_, *driver_, frame(3, 999, 999, 10), 0.1));
  EXPECT_EQ(counters().duplicates, 2U);
  EXPECT_FALSE(driver_->read(2, 0.1).has_value());

  ASSERT_TRUE(deliver(board_, *driver_, frame(4, 110, 90, 10), 0.15));
  const auto r = driver_->read(3, 0.15);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 10 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, -10 * kRadPerTick);
  EXPECT_EQ(counters().frames_rx, 2U);
  EXPECT_EQ(counters().seq_gaps, 0U);
}

TEST_F(SerialDriverTest, OlderFrameAfterANewerOneIsRefused) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(10, 100, 100, 0), 0.0));
  ASSERT_TRUE(deliver(board_, *driver_, frame(12, 300, 300, 20), 0.05));  // 11 overtaken
  ASSERT_TRUE(deliver(board_, *driver_, frame(11, 200, 200, 10), 0.06));  // late
  EXPECT_EQ(counters().duplicates, 1U);
  EXPECT_EQ(counters().seq_gaps, 1U);
  auto r = driver_->read(0, 0.06);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.ticks_right, 300);  // not the late one
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 20 * kTc);

  ASSERT_TRUE(deliver(board_, *driver_, frame(13, 310, 305, 30), 0.1));
  r = driver_->read(1, 0.1);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 10 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, 5 * kRadPerTick);
  EXPECT_EQ(counters().seq_gaps, 1U);
}

TEST_F(SerialDriverTest, SeqGapsAreCounted) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 0, 0, 0), 0.0));
  ASSERT_TRUE(deliver(board_, *driver_, frame(1, 0, 0, 10), 0.05));
  EXPECT_EQ(counters().seq_gaps, 0U);
  ASSERT_TRUE(deliver(board_, *driver_, frame(4, 0, 0, 40), 0.2));
  EXPECT_EQ(counters().seq_gaps, 2U);
  ASSERT_TRUE(deliver(board_, *driver_, frame(250, 0, 0, 50), 0.25));  // distance 246: old
  EXPECT_EQ(counters().duplicates, 1U);
  ASSERT_TRUE(deliver(board_, *driver_, frame(132, 0, 0, 60), 0.3));  // distance 128: accepted
  EXPECT_EQ(counters().seq_gaps, 2U + 127U);
  ASSERT_TRUE(deliver(board_, *driver_, frame(3, 0, 0, 70), 0.35));  // 132 → 3 wraps: 127
  EXPECT_EQ(counters().seq_gaps, 2U + 127U + 126U);
  EXPECT_EQ(counters().frames_rx, 5U);
}

TEST_F(SerialDriverTest, GarbageWithFalseSyncBytesIsRefusedAndCounted) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 100, 100, 0), 0.0));
  ASSERT_TRUE(driver_->read(0, 0.0).has_value());
  // 12 bytes: a false sync whose header announces 15 payload bytes (bad length), then noise.
  const Bytes bad_length{0xA5, 0x2F, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A};
  ASSERT_TRUE(deliver(board_, *driver_, bad_length, 0.01));
  EXPECT_EQ(counters().bad_frames, 1U);
  EXPECT_EQ(counters().resyncs, 11U);
  // False syncs with unknown types: each one a bad frame.
  const Bytes unknown{0xA5, 0xA5, 0xA5, 0x31, 0x00};
  ASSERT_TRUE(deliver(board_, *driver_, unknown, 0.02));
  EXPECT_EQ(counters().bad_frames, 4U);
  EXPECT_EQ(counters().resyncs, 13U);
  EXPECT_EQ(counters().crc_errors, 0U);

  ASSERT_TRUE(deliver(board_, *driver_, frame(1, 120, 80, 10), 0.05));
  const auto r = driver_->read(1, 0.05);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 20 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, -20 * kRadPerTick);
  EXPECT_EQ(driver_->status().state, LinkState::kUp);
}

TEST_F(SerialDriverTest, CommandFramesFromTheBoardSideAreBadFrames) {
  CommandFrame c;
  c.seq = 1;
  c.level_right = 10;
  Bytes reserved = bytes_of(link::encode(c));
  reserved[3] = 0x80;  // a reserved flag, with a CRC that matches
  const std::uint16_t crc = link::crc16_ccitt_false(std::span(reserved).subspan(1, 5));
  reserved[6] = static_cast<std::uint8_t>(crc >> 8);
  reserved[7] = static_cast<std::uint8_t>(crc & 0xFF);
  ASSERT_TRUE(deliver(board_, *driver_, bytes_of(link::encode(c)) + reserved, 0.0));
  EXPECT_EQ(counters().bad_frames, 2U);  // the wrong direction; a bad payload
  EXPECT_EQ(counters().crc_errors, 0U);
  EXPECT_EQ(counters().frames_rx, 0U);
  EXPECT_FALSE(driver_->read(0, 0.0).has_value());
}

TEST_F(SerialDriverTest, RandomBytesBetweenFramesLoseNoFrame) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> count(0, 25);
  Bytes stream;
  constexpr int kFrames = 40;
  for (int i = 0; i < kFrames; ++i) {
    const int n = count(rng);
    for (int j = 0; j < n; ++j) {
      // Half of the noise are false sync bytes.
      stream.push_back(j % 2 == 0 ? link::kFrameSync : static_cast<std::uint8_t>(byte(rng)));
    }
    stream =
        stream + bytes_of(frame(static_cast<std::uint8_t>(i), static_cast<std::uint16_t>(i * 7),
                                static_cast<std::uint16_t>(65535 - i * 3),
                                static_cast<std::uint8_t>(i * 10)));
  }
  // What the decoder itself makes of it: the driver must map exactly this into its counters.
  link::FrameDecoder reference;
  std::uint64_t ref_crc = 0;
  std::uint64_t ref_other = 0;
  reference.feed(stream, [&](const DecodeEvent& e) {
    if (e.status == DecodeStatus::kBadCrc) ++ref_crc;
    if (e.status != DecodeStatus::kEncoders) ++ref_other;  // a command: the wrong direction
  });
  ref_other -= ref_crc;
  ASSERT_EQ(reference.stats().frames, static_cast<std::uint64_t>(kFrames));

  ASSERT_TRUE(deliver(board_, *driver_, stream, 1.0));
  EXPECT_EQ(counters().frames_rx, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(counters().crc_errors, ref_crc);
  EXPECT_EQ(counters().bad_frames, ref_other);
  EXPECT_GT(counters().crc_errors + counters().bad_frames, 0U);
  EXPECT_EQ(counters().resyncs, reference.stats().bytes_skipped);
  EXPECT_EQ(counters().seq_gaps + counters().duplicates, 0U);
  const auto r = driver_->read(0, 1.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.seq, static_cast<std::uint32_t>(kFrames - 1));
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, (kFrames - 1) * 7 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, -(kFrames - 1) * 3 * kRadPerTick);
}

// --- commands ------------------------------------------------------------------------------

TEST_F(SerialDriverTest, CommandArrivesAsAValidFrameWithTheLevels) {
  const robot::EmulatorConfig board = robot::make_profile("supermario");
  const std::vector<WheelSpeeds> speeds{{1.0, -0.5}, {0.0, 3.3}, {1000.0, -1000.0}};
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    driver_->write(speeds[i], 0.05 * static_cast<double>(i));
  }
  const auto events = board_.receive(speeds.size());
  ASSERT_EQ(events.size(), speeds.size());
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    ASSERT_EQ(events[i].status, DecodeStatus::kCommand) << i;
    EXPECT_EQ(events[i].command.seq, i);
    EXPECT_EQ(events[i].command.level_right, robot::command_level(board, speeds[i].right)) << i;
    EXPECT_EQ(events[i].command.level_left, robot::command_level(board, speeds[i].left)) << i;
  }
  EXPECT_EQ(events[0].command.level_right, 13);  // 1 rad/s in steps of 0.0785 rad/s
  EXPECT_EQ(events[2].command.level_right, 255);
  EXPECT_EQ(events[2].command.level_left, -255);
  EXPECT_EQ(board_.decoder_stats().rejected, 0U);
  EXPECT_EQ(counters().frames_tx, 3U);
  EXPECT_EQ(counters().bytes_tx, 24U);
  EXPECT_EQ(counters().superseded, 0U);
}

TEST(SerialDriverCommands, AreNeverQueuedBehindEachOtherAndNeverCutShort) {
  Board board;
  SerialDriver d(config_for(board.path()), 0.0);
  // The board does not read: the kernel's buffer fills, then every new command replaces the
  // unsent one. Three stray bytes after each command (another writer on the slave) make the
  // kernel's buffer end inside a frame, so that the driver has to finish a partly written one.
  const int stray_fd = board.slave_fd();
  ASSERT_EQ(::fcntl(stray_fd, F_SETFL, ::fcntl(stray_fd, F_GETFL) | O_NONBLOCK), 0);
  const std::array<std::uint8_t, 3> zeros{};
  std::size_t strays = 0;
  std::uint64_t writes = 0;
  while (d.status().counters.superseded < 5 && writes < 200000) {
    d.write({1.0, 1.0}, 0.0);
    ++writes;
    if (d.status().counters.bytes_tx % 8 != 0) continue;  // not into a frame
    const ssize_t n = ::write(stray_fd, zeros.data(), zeros.size());
    if (n > 0) strays += static_cast<std::size_t>(n);
  }
  board.release_slave();
  auto c = d.status().counters;
  ASSERT_EQ(c.superseded, 5U);
  const std::uint64_t in_driver = writes - c.frames_tx - c.superseded;
  const bool partly_written = c.bytes_tx % 8 != 0;
  EXPECT_EQ(in_driver, partly_written ? 2U : 1U);  // the newest, and a partly written older one
  if (!partly_written) std::printf("note: the kernel took whole frames only\n");

  // The board drains the line; the driver sends what it holds: nothing garbled or cut, seq
  // increasing, the newest command last.
  std::size_t received_bytes = 0;
  const auto deadline = Clock::now() + std::chrono::milliseconds(kTimeoutMs);
  while (received_bytes < d.status().counters.bytes_tx + strays ||
         d.status().counters.frames_tx + d.status().counters.superseded < writes) {
    ASSERT_LT(Clock::now(), deadline);
    pollfd p{board.master_fd(), POLLIN, 0};
    (void)::poll(&p, 1, 20);
    received_bytes += board.read_available();
    d.finish_period(0.05);
  }
  c = d.status().counters;
  const auto got = board.receive(0, 0);
  EXPECT_EQ(board.decoder_stats().rejected, 0U);
  EXPECT_EQ(board.decoder_stats().bytes_skipped, strays);
  ASSERT_EQ(got.size(), c.frames_tx);
  ASSERT_EQ(got.front().command.seq, 0U);
  std::uint64_t skipped = 0;  // the superseded commands' seq numbers
  for (std::size_t i = 1; i < got.size(); ++i) {
    const std::uint8_t dist = link::seq_distance(got[i - 1].command.seq, got[i].command.seq);
    ASSERT_GE(dist, 1U) << i;
    ASSERT_LE(dist, 128U) << i;
    skipped += dist - 1U;
  }
  EXPECT_EQ(skipped, c.superseded);
  EXPECT_EQ(got.back().command.seq, static_cast<std::uint8_t>(writes - 1));
  EXPECT_EQ(received_bytes, c.bytes_tx + strays);
  EXPECT_EQ(c.frames_tx + c.superseded, writes);
  EXPECT_EQ(d.status().state, LinkState::kUp);
}

// --- link supervision ----------------------------------------------------------------------

TEST_F(SerialDriverTest, HangUpTakesTheLinkDownWithinOnePump) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 1, 1, 0), 0.0));
  ASSERT_TRUE(deliver(board_, *driver_, frame(1, 2, 2, 10), 0.04));  // unread when it hangs up
  const int fd = driver_->wait_fd();
  board_.hang_up();
  wait_for_event(fd);
  driver_->finish_period(0.05);
  const auto s = driver_->status();
  EXPECT_EQ(s.state, LinkState::kDown);
  EXPECT_NE(s.reason.find("device " + board_.path()), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("hung up"), std::string::npos) << s.reason;
  EXPECT_EQ(s.counters.link_downs, 1U);
  EXPECT_EQ(driver_->wait_fd(), -1);
  EXPECT_FALSE(driver_->read(1, 0.05).has_value());  // down: no report

  driver_->write({1.0, 1.0}, 0.06);  // dropped, counted, no crash
  EXPECT_EQ(driver_->status().counters.superseded, 1U);
  EXPECT_EQ(driver_->status().counters.frames_tx, 0U);
  // Without reconnect it stays closed.
  driver_->finish_period(100.0);
  EXPECT_EQ(driver_->wait_fd(), -1);
  EXPECT_EQ(driver_->status().counters.link_downs, 1U);
  EXPECT_EQ(driver_->status().counters.reconnects, 0U);
}

TEST_F(SerialDriverTest, WriteToAHungUpDeviceTakesTheLinkDown) {
  const int fd = driver_->wait_fd();
  board_.hang_up();
  wait_for_event(fd);
  driver_->write({1.0, 1.0}, 0.05);  // before any pump noticed: the write fails (EIO)
  const auto s = driver_->status();
  EXPECT_EQ(s.state, LinkState::kDown);
  EXPECT_EQ(s.reason,
            "device " + board_.path() + ": hung up (EIO): the board or adapter is unplugged");
  EXPECT_EQ(s.counters.frames_tx, 0U);
  EXPECT_EQ(s.counters.link_downs, 1U);
  EXPECT_EQ(driver_->wait_fd(), -1);
}

TEST_F(SerialDriverTest, HangUpWhileSilentIsNotASecondLinkDown) {
  driver_->finish_period(0.3);
  ASSERT_EQ(driver_->status().state, LinkState::kDown);
  const int fd = driver_->wait_fd();
  board_.hang_up();
  wait_for_event(fd);
  driver_->finish_period(0.35);
  const auto s = driver_->status();
  EXPECT_EQ(s.counters.link_downs, 1U);
  EXPECT_NE(s.reason.find("hung up"), std::string::npos) << s.reason;
  EXPECT_EQ(driver_->wait_fd(), -1);
}

TEST_F(SerialDriverTest, SilenceTakesTheLinkDownAndTheNextFrameIsANewBaseline) {
  ASSERT_TRUE(deliver(board_, *driver_, frame(0, 100, 100, 0), 1.0));
  ASSERT_TRUE(driver_->read(0, 1.0).has_value());
  driver_->finish_period(1.2);
  EXPECT_EQ(driver_->status().state, LinkState::kUp);
  driver_->finish_period(1.3);
  auto s = driver_->status();
  EXPECT_EQ(s.state, LinkState::kDown);
  EXPECT_EQ(s.reason, "device " + board_.path() + ": silent for 0.25 s (no valid frame)");
  EXPECT_EQ(s.counters.link_downs, 1U);
  EXPECT_GE(driver_->wait_fd(), 0);  // a silent device stays open
  driver_->write({1.0, 1.0}, 1.3);
  EXPECT_EQ(driver_->status().counters.superseded, 1U);
  driver_->finish_period(1.5);
  EXPECT_EQ(driver_->status().counters.link_downs, 1U);  // counted once

  // Back with the wheels moved: the first frame reports no motion (nothing across the gap).
  ASSERT_TRUE(deliver(board_, *driver_, frame(30, 900, 50, 200), 2.0));
  s = driver_->status();
  EXPECT_EQ(s.state, LinkState::kUp);
  EXPECT_EQ(s.reason, "");
  EXPECT_EQ(s.counters.seq_gaps, 0U);  // not counted across an outage
  auto r = driver_->read(1, 2.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.seq, 1U);
  EXPECT_EQ(r->sample.dphi_right_rad, 0.0);
  EXPECT_EQ(r->sample.dphi_left_rad, 0.0);
  EXPECT_EQ(r->sample.ticks_right, 900);
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 1.0 + 200 * kTc);  // 1 s < one wrap of the cycle byte
  ASSERT_TRUE(deliver(board_, *driver_, frame(31, 910, 40, 210), 2.05));
  r = driver_->read(2, 2.05);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 10 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, -10 * kRadPerTick);

  // Commands flow again.
  driver_->write({1.0, 1.0}, 2.05);
  EXPECT_EQ(driver_->status().counters.frames_tx, 1U);
}

TEST_F(SerialDriverTest, SilenceFromTheStart) {
  driver_->finish_period(0.2);
  EXPECT_EQ(driver_->status().state, LinkState::kUp);
  driver_->finish_period(0.3);
  EXPECT_EQ(driver_->status().state, LinkState::kDown);
  EXPECT_EQ(driver_->status().counters.link_downs, 1U);
  ASSERT_TRUE(deliver(board_, *driver_, frame(9, 5, 5, 0), 0.4));
  EXPECT_EQ(driver_->status().state, LinkState::kUp);
  const auto r = driver_->read(0, 0.4);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 0.4);
}

TEST_F(SerialDriverTest, DuplicatesDoNotKeepTheLinkUp) {
  const Bytes f = bytes_of(frame(0, 1, 1, 0));
  ASSERT_TRUE(deliver(board_, *driver_, f, 0.0));
  ASSERT_TRUE(deliver(board_, *driver_, f, 0.2));
  driver_->finish_period(0.3);
  EXPECT_EQ(driver_->status().state, LinkState::kDown);
}

TEST(SerialDriverReconnect, ReopensTheSymlinkAfterTheBackoffAndComesUpAtTheNextFrame) {
  TempDir dir;
  const std::string link_path = dir.file("wheels");
  auto first = std::make_unique<Board>();
  replace_symlink(first->path(), link_path);
  SerialDriverConfig c = config_for(link_path);
  c.reconnect = true;
  c.backoff_initial_s = 0.125;
  SerialDriver d(c, 0.0);
  first->release_slave();
  ASSERT_TRUE(deliver(*first, d, frame(50, 1000, 2000, 0), 0.5));
  ASSERT_TRUE(d.read(0, 0.5).has_value());

  const int fd = d.wait_fd();
  first->hang_up();
  wait_for_event(fd);
  d.finish_period(1.0);
  ASSERT_EQ(d.status().state, LinkState::kDown);
  EXPECT_NE(d.status().reason.find(link_path), std::string::npos) << d.status().reason;
  EXPECT_EQ(d.wait_fd(), -1);
  EXPECT_EQ(d.status().counters.link_downs, 1U);

  Board second;  // the board is back on another pty
  replace_symlink(second.path(), link_path);
  d.finish_period(1.1);
  EXPECT_EQ(d.wait_fd(), -1);  // still waiting out the backoff
  d.finish_period(1.125);
  ASSERT_GE(d.wait_fd(), 0);
  second.release_slave();
  EXPECT_EQ(d.status().counters.reconnects, 1U);
  EXPECT_EQ(d.status().state, LinkState::kDown);  // until a good frame
  EXPECT_NE(d.status().reason.find("reopened"), std::string::npos) << d.status().reason;
  EXPECT_FALSE(d.read(1, 1.125).has_value());

  // Counters of another board: the first frame is the baseline, its time the arrival.
  ASSERT_TRUE(deliver(second, d, frame(3, 7, 9, 100), 1.2));
  EXPECT_EQ(d.status().state, LinkState::kUp);
  EXPECT_EQ(d.status().reason, "");
  auto r = d.read(2, 1.2);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sample.dphi_right_rad, 0.0);
  EXPECT_EQ(r->sample.dphi_left_rad, 0.0);
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 1.2);
  ASSERT_TRUE(deliver(second, d, frame(4, 17, 4, 110), 1.25));
  r = d.read(3, 1.25);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->sample.dphi_right_rad, 10 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.dphi_left_rad, -5 * kRadPerTick);
  EXPECT_DOUBLE_EQ(r->sample.stamp_s, 1.2 + 10 * kTc);

  d.write({-1.0, 1.0}, 1.25);  // commands reach the new board
  const auto events = second.receive(1);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].status, DecodeStatus::kCommand);
  EXPECT_EQ(events[0].command.level_right, -13);
  EXPECT_EQ(d.status().counters.reconnects, 1U);
  EXPECT_EQ(d.status().counters.link_downs, 1U);
}

TEST(SerialDriverReconnect, BackoffDoublesUpToTheMaximumAndResetsAfterAReopen) {
  TempDir dir;
  const std::string link_path = dir.file("wheels");
  auto board = std::make_unique<Board>();
  replace_symlink(board->path(), link_path);
  SerialDriverConfig c = config_for(link_path);
  c.reconnect = true;
  c.backoff_initial_s = 0.125;
  c.backoff_max_s = 0.375;
  SerialDriver d(c, 0.0);
  board->release_slave();

  const int fd = d.wait_fd();
  replace_symlink(dir.file("nothing"), link_path);  // reopening fails until it points at a pty
  board->hang_up();
  wait_for_event(fd);
  d.finish_period(1.0);  // lost: first attempt at 1.125
  ASSERT_EQ(d.wait_fd(), -1);
  d.finish_period(1.125);  // fails: next at 1.375 (0.25)
  d.finish_period(1.375);  // fails: the wait doubles to 0.5, capped to 0.375: next at 1.75
  board = std::make_unique<Board>();
  replace_symlink(board->path(), link_path);
  d.finish_period(1.625);  // doubled: not before 1.75
  EXPECT_EQ(d.wait_fd(), -1);
  d.finish_period(1.75);  // capped: not as late as 1.875
  ASSERT_GE(d.wait_fd(), 0);
  board->release_slave();
  EXPECT_EQ(d.status().counters.reconnects, 1U);
  EXPECT_EQ(d.status().counters.link_downs, 1U);  // never up since

  // Lost again: the wait starts from backoff_initial_s again.
  ASSERT_TRUE(deliver(*board, d, frame(0, 0, 0, 0), 1.8));
  ASSERT_EQ(d.status().state, LinkState::kUp);
  const int fd2 = d.wait_fd();
  auto third = std::make_unique<Board>();
  replace_symlink(third->path(), link_path);
  board->hang_up();
  wait_for_event(fd2);
  d.finish_period(2.0);
  ASSERT_EQ(d.wait_fd(), -1);
  EXPECT_EQ(d.status().counters.link_downs, 2U);
  d.finish_period(2.1);
  EXPECT_EQ(d.wait_fd(), -1);
  d.finish_period(2.125);
  EXPECT_GE(d.wait_fd(), 0);
  EXPECT_EQ(d.status().counters.reconnects, 2U);
}

TEST(SerialDriverReconnect, SilentReopenedDeviceSaysSo) {
  TempDir dir;
  const std::string link_path = dir.file("wheels");
  Board board;
  replace_symlink(board.path(), link_path);
  SerialDriverConfig c = config_for(link_path);
  c.reconnect = true;
  SerialDriver d(c, 0.0);
  board.release_slave();
  const int fd = d.wait_fd();
  Board second;
  replace_symlink(second.path(), link_path);
  board.hang_up();
  wait_for_event(fd);
  d.finish_period(1.0);
  d.finish_period(1.2);  // reopened
  ASSERT_GE(d.wait_fd(), 0);
  second.release_slave();
  d.finish_period(1.5);  // nothing valid for longer than the silence time-out
  EXPECT_EQ(d.status().state, LinkState::kDown);
  EXPECT_NE(d.status().reason.find("silent for 0.25 s"), std::string::npos) << d.status().reason;
  EXPECT_EQ(d.status().counters.link_downs, 1U);
}

// --- opening and configuration -------------------------------------------------------------

TEST(SerialDriverOpen, MissingDeviceWithoutReconnectThrowsNamingIt) {
  TempDir dir;
  const std::string path = dir.file("ttyUSB7");
  try {
    SerialDriver d(config_for(path), 0.0);
    FAIL() << "no exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.code().value(), ENOENT);
  }
}

TEST(SerialDriverOpen, MissingDeviceWithReconnectStartsDownAndOpensWhenItAppears) {
  TempDir dir;
  const std::string path = dir.file("ttyUSB7");
  SerialDriverConfig c = config_for(path);
  c.reconnect = true;
  SerialDriver d(c, 0.0);
  EXPECT_EQ(d.status().state, LinkState::kDown);
  EXPECT_NE(d.status().reason.find(path), std::string::npos) << d.status().reason;
  EXPECT_EQ(d.wait_fd(), -1);
  EXPECT_EQ(d.status().counters.link_downs, 0U);  // it was never up
  EXPECT_FALSE(d.read(0, 0.0).has_value());
  d.write({1.0, 1.0}, 0.0);
  EXPECT_EQ(d.status().counters.superseded, 1U);

  Board board;
  replace_symlink(board.path(), path);
  d.finish_period(0.1);  // backoff_initial_s
  ASSERT_GE(d.wait_fd(), 0);
  board.release_slave();
  EXPECT_EQ(d.status().counters.reconnects, 0U);  // opened, not reopened
  EXPECT_EQ(d.status().state, LinkState::kDown);
  ASSERT_TRUE(deliver(board, d, frame(0, 1, 2, 3), 0.15));
  EXPECT_EQ(d.status().state, LinkState::kUp);
  EXPECT_TRUE(d.read(1, 0.15).has_value());
}

TEST(SerialDriverOpen, NotATerminalIsRefused) {
  TempDir dir;
  const std::string path = dir.file("plain");
  const int fd = ::open(path.c_str(), O_CREAT | O_WRONLY, 0600);
  ASSERT_GE(fd, 0);
  ::close(fd);
  try {
    SerialDriver d(config_for(path), 0.0);
    FAIL() << "no exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(SerialDriverConfigTest, BadBaudNamesTheValue) {
  SerialDriverConfig c = config_for("/dev/null");
  c.baud = 4801;
  try {
    SerialDriver d(c, 0.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4801"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4800"), std::string::npos) << e.what();
  }
}

TEST(SerialDriverConfigTest, ValidateNamesTheBadField) {
  const auto message = [](const SerialDriverConfig& c) -> std::string {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const SerialDriverConfig good = config_for("/dev/ttyUSB0");
  EXPECT_EQ(message(good), "");

  SerialDriverConfig c = good;
  c.device.clear();
  EXPECT_NE(message(c).find("device"), std::string::npos);
  c = good;
  c.backoff_initial_s = 0.0;
  EXPECT_NE(message(c).find("backoff_initial_s"), std::string::npos);
  c = good;
  c.backoff_initial_s = std::nan("");
  EXPECT_NE(message(c).find("backoff_initial_s"), std::string::npos);
  c = good;
  c.backoff_initial_s = 3.0;  // above backoff_max_s
  EXPECT_NE(message(c).find("backoff_max_s"), std::string::npos);
  c = good;
  c.backoff_max_s = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(c).find("backoff_max_s"), std::string::npos);
  c = good;
  c.silence_timeout_s = -1.0;
  EXPECT_NE(message(c).find("silence_timeout_s"), std::string::npos);
  c = good;
  c.board.ticks_per_rev = 0;
  EXPECT_NE(message(c).find("ticks_per_rev"), std::string::npos);
  // The constructor validates before it touches the device.
  EXPECT_THROW(SerialDriver(c, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::serial
