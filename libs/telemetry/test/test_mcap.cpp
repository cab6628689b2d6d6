// The MCAP writer against the specification (https://mcap.dev/spec): the file is walked record by
// record here and every offset, length and CRC the summary gives is checked; a reader written
// elsewhere (npm's @mcap/core) checks it again in tests/system/mcap.sh.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "wmr/telemetry/mcap.hpp"

namespace wmr::telemetry {
namespace {

namespace fs = std::filesystem;

struct Rec {
  std::uint8_t op;
  std::uint64_t offset;  ///< of the opcode
  std::string body;
};

template <class T>
T num(const std::string& s, std::size_t at) {
  T v{};
  EXPECT_LE(at + sizeof(T), s.size());
  if (at + sizeof(T) <= s.size()) std::memcpy(&v, s.data() + at, sizeof(T));
  return v;
}

/// Walks `<op><u64 len><body>` records from `at` to `end`.
std::vector<Rec> walk(const std::string& s, std::uint64_t at, std::uint64_t end) {
  std::vector<Rec> out;
  while (at < end) {
    const auto op = static_cast<std::uint8_t>(s[at]);
    const auto len = num<std::uint64_t>(s, at + 1);
    EXPECT_LE(at + 9 + len, end) << "record at " << at << " overruns";
    if (at + 9 + len > end) break;
    out.push_back({op, at, s.substr(at + 9, len)});
    at += 9 + len;
  }
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class Mcap : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() /
                 ("wmr_mcap_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                  "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
};

TEST(Crc32, IsTheZlibOne) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(crc32("6789", crc32("12345")), 0xCBF43926U);  // continued
  EXPECT_EQ(crc32(""), 0U);
}

TEST_F(Mcap, EveryOffsetLengthAndCrcOfTheSummaryHolds) {
  const fs::path p = dir / "a.mcap";
  McapOptions o;
  o.chunk_bytes = 200;  // several chunks
  {
    McapWriter w(p, o);
    const auto s = w.add_schema("wmr::msg::X", "omgidl", "module wmr { };");
    const auto a = w.add_channel(s, "mario/a", "cdr", {{"qos_profile", "state"}});
    const auto b = w.add_channel(s, "mario/b", "cdr");
    w.add_metadata("wmr-recording", {{"mode", "lockstep"}});
    for (std::uint32_t i = 0; i < 40; ++i) {
      const std::vector<std::uint8_t> data(4 + i % 7, static_cast<std::uint8_t>(i));
      w.write(i % 3 == 0 ? b : a, i, 1000 + 10 * i, 1000 + 10 * i, data);
    }
    w.close();
    EXPECT_EQ(w.messages(), 40U);
    EXPECT_EQ(w.bytes_written(), fs::file_size(p));
  }
  const std::string f = read_file(p);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 16U + 29U);
  ASSERT_EQ(f.substr(0, 8), magic);
  ASSERT_EQ(f.substr(f.size() - 8), magic);
  // Footer: the last record before the magic.
  const std::uint64_t footer = f.size() - 8 - 29;
  ASSERT_EQ(static_cast<std::uint8_t>(f[footer]), 0x02);
  const auto summary_start = num<std::uint64_t>(f, footer + 9);
  const auto summary_offset_start = num<std::uint64_t>(f, footer + 17);
  const auto summary_crc = num<std::uint32_t>(f, footer + 25);
  EXPECT_EQ(crc32(std::string_view(f).substr(summary_start, footer + 25 - summary_start)),
            summary_crc);
  // Data section: Header, chunks each followed by message indexes, metadata, Data End.
  const auto data = walk(f, 8, summary_start);
  ASSERT_FALSE(data.empty());
  EXPECT_EQ(data.front().op, 0x01);
  ASSERT_EQ(data.back().op, 0x0F);
  EXPECT_EQ(num<std::uint32_t>(data.back().body, 0),
            crc32(std::string_view(f).substr(0, data.back().offset)));
  std::map<std::uint64_t, const Rec*> at;
  for (const auto& r : data) at[r.offset] = &r;
  // Summary: groups found by the summary offsets, each of one opcode.
  const auto summary = walk(f, summary_start, summary_offset_start);
  const auto offsets = walk(f, summary_offset_start, footer);
  std::map<std::uint8_t, int> groups;
  for (const auto& so : offsets) {
    ASSERT_EQ(so.op, 0x0E);
    const auto op = static_cast<std::uint8_t>(so.body[0]);
    const auto start = num<std::uint64_t>(so.body, 1);
    const auto length = num<std::uint64_t>(so.body, 9);
    for (const auto& r : walk(f, start, start + length)) EXPECT_EQ(r.op, op);
    groups[op] = 1;
  }
  for (const int op : {0x03, 0x04, 0x0B, 0x0D, 0x08}) {
    EXPECT_TRUE(groups.count(static_cast<std::uint8_t>(op))) << op;
  }
  std::uint64_t indexed = 0;
  int chunks = 0;
  for (const auto& r : summary) {
    if (r.op == 0x0B) {  // Statistics
      EXPECT_EQ(num<std::uint64_t>(r.body, 0), 40U);
      EXPECT_EQ(num<std::uint16_t>(r.body, 8), 1U);   // schemas
      EXPECT_EQ(num<std::uint32_t>(r.body, 10), 2U);  // channels
      EXPECT_EQ(num<std::uint32_t>(r.body, 18), 1U);  // metadata
      EXPECT_EQ(num<std::uint64_t>(r.body, 26), 1000U);
      EXPECT_EQ(num<std::uint64_t>(r.body, 34), 1390U);
    }
    if (r.op == 0x0D) {  // Metadata Index -> a Metadata record
      const auto off = num<std::uint64_t>(r.body, 0);
      ASSERT_TRUE(at.count(off));
      EXPECT_EQ(at[off]->op, 0x0C);
      EXPECT_EQ(num<std::uint64_t>(r.body, 8), at[off]->body.size() + 9);
    }
    if (r.op != 0x08) continue;  // Chunk Index -> the chunk and its message indexes
    ++chunks;
    const auto start_t = num<std::uint64_t>(r.body, 0);
    const auto end_t = num<std::uint64_t>(r.body, 8);
    const auto off = num<std::uint64_t>(r.body, 16);
    const auto len = num<std::uint64_t>(r.body, 24);
    ASSERT_TRUE(at.count(off));
    const Rec& chunk = *at[off];
    ASSERT_EQ(chunk.op, 0x06);
    EXPECT_EQ(chunk.body.size() + 9, len);
    const auto usize = num<std::uint64_t>(chunk.body, 16);
    const auto ucrc = num<std::uint32_t>(chunk.body, 24);
    EXPECT_EQ(num<std::uint32_t>(chunk.body, 28), 0U);  // compression ""
    const auto rlen = num<std::uint64_t>(chunk.body, 32);
    ASSERT_EQ(rlen, usize);
    const std::string records = chunk.body.substr(40, rlen);
    EXPECT_EQ(crc32(records), ucrc);
    const auto inner = walk(records, 0, records.size());
    std::map<std::uint64_t, std::uint64_t> message_at;  // offset in chunk -> log time
    for (const auto& m : inner) {
      if (m.op == 0x05) message_at[m.offset] = num<std::uint64_t>(m.body, 6);
    }
    const auto map_len = num<std::uint32_t>(r.body, 32);
    for (std::uint32_t k = 0; k < map_len; k += 10) {
      const auto idx_off = num<std::uint64_t>(r.body, 36 + k + 2);
      ASSERT_TRUE(at.count(idx_off));
      const Rec& idx = *at[idx_off];
      ASSERT_EQ(idx.op, 0x07);
      EXPECT_EQ(num<std::uint16_t>(idx.body, 0), num<std::uint16_t>(r.body, 36 + k));
      const auto n = num<std::uint32_t>(idx.body, 2);
      for (std::uint32_t e = 0; e < n; e += 16) {
        const auto t = num<std::uint64_t>(idx.body, 6 + e);
        const auto m_off = num<std::uint64_t>(idx.body, 14 + e);
        ASSERT_TRUE(message_at.count(m_off)) << "index entry points at no message";
        EXPECT_EQ(message_at[m_off], t);
        EXPECT_GE(t, start_t);
        EXPECT_LE(t, end_t);
        ++indexed;
      }
    }
  }
  EXPECT_GT(chunks, 2);
  EXPECT_EQ(indexed, 40U);
}

TEST_F(Mcap, ExistingFileUnknownChannelAndUnwritablePlaceAreRefusedByName) {
  const fs::path p = dir / "b.mcap";
  { std::ofstream(p) << "x"; }
  try {
    McapWriter w(p);
    FAIL() << "an existing file was overwritten";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("b.mcap: exists"), std::string::npos) << e.what();
  }
  McapWriter w(p, {}, /*overwrite=*/true);
  EXPECT_THROW(w.write(0, 0, 0, 0, {}), std::invalid_argument);
  EXPECT_THROW(w.add_channel(3, "t", "cdr"), std::invalid_argument);
  try {
    McapWriter bad(dir / "no" / "such" / "c.mcap");
    FAIL() << "created in a missing folder";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("c.mcap: cannot create it"), std::string::npos)
        << e.what();
  }
}

TEST_F(Mcap, AKilledWriterLeavesEveryCompleteChunk) {
  const fs::path p = dir / "k.mcap";
  McapOptions o;
  o.chunk_bytes = 100;
  McapWriter w(p, o);  // not closed while the file is read: as if the process died now
  const auto c = w.add_channel(0, "t", "json");
  for (std::uint32_t i = 0; i < 10; ++i) {
    const std::vector<std::uint8_t> data(60, 1);
    w.write(c, i, i, i, data);
  }
  const std::string f = read_file(p);  // what is on disk now
  const auto recs = walk(f, 8, f.size());
  ASSERT_GE(recs.size(), 2U);
  std::size_t chunks = 0;
  for (const auto& r : recs) chunks += r.op == 0x06 ? 1 : 0;
  EXPECT_EQ(chunks, 10U);           // each 60-byte message closes a chunk of > 100 bytes
  EXPECT_EQ(recs.back().op, 0x07);  // the last complete record: a message index
}

}  // namespace
}  // namespace wmr::telemetry
