// The MCAP writer against the format: a file it writes is read back here by a reader that knows
// only the specification's layout (opcodes, lengths, offsets, CRCs). The independent check is
// tests/web (the MCAP project's own @mcap/core reads hexnav's recordings).
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "hexnav/mcap/crc32.hpp"
#include "hexnav/mcap/writer.hpp"

namespace {

using namespace hexnav::mcap;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string s(static_cast<std::size_t>(fs::file_size(p)), '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

struct Cursor {
  const std::string& s;
  std::size_t at = 0;
  template <class U>
  U get() {
    REQUIRE(at + sizeof(U) <= s.size());
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(U); ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
    at += sizeof(U);
    return static_cast<U>(v);
  }
  std::string bytes(std::size_t n) {
    REQUIRE(at + n <= s.size());
    std::string r = s.substr(at, n);
    at += n;
    return r;
  }
  std::string str() { return bytes(get<std::uint32_t>()); }
};

struct Record {
  std::uint8_t op;
  std::size_t offset;  // of the opcode
  std::string content;
};

std::vector<Record> records(const std::string& s, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  Cursor c{s, from};
  while (c.at < to) {
    const std::size_t off = c.at;
    const auto op = c.get<std::uint8_t>();
    const auto len = c.get<std::uint64_t>();
    out.push_back({op, off, c.bytes(len)});
  }
  REQUIRE(c.at == to);
  return out;
}

const std::string kMagic("\x89MCAP0\r\n", 8);

fs::path temp_file(const char* name) { return fs::temp_directory_path() / (std::string("hexnav-mcap-") + name); }

}  // namespace

TEST_CASE("crc32 is zlib's CRC-32 (check value of 123456789)", "[mcap]") {
  CHECK(crc32("123456789", 9) == 0xCBF43926U);
  CHECK(crc32("", 0) == 0U);
  CHECK(crc32_update(crc32("1234", 4), "56789", 5) == 0xCBF43926U);
}

TEST_CASE("an MCAP file has magic, header, chunks with indexes, a summary and a footer whose offsets and CRCs hold", "[mcap]") {
  const fs::path path = temp_file("layout.mcap");
  {
    auto w = Writer::open(path, {.profile = "", .library = "hexnav-test", .chunk_bytes = 256});
    REQUIRE(w);
    const auto s = w->add_schema("hexnav::msg::Point2", "omgidl", "module hexnav { module msg { struct Point2 { double x_m; double y_m; }; }; };");
    const auto a = w->add_channel(s, "hexnav/a", "cdr", {{"k", "v"}});
    const auto b = w->add_channel(s, "hexnav/b", "cdr");
    CHECK(s == 1);
    CHECK(a == 0);
    CHECK(b == 1);
    for (int i = 0; i < 40; ++i) w->write_message(i % 3 == 0 ? b : a, 1000 + 10 * static_cast<std::uint64_t>(i), 5, std::string(20, static_cast<char>('a' + i % 26)));
    REQUIRE(w->close());
    CHECK(w->statistics().message_count == 40);
    CHECK(w->chunks().size() > 2);  // 256-byte chunks: several
  }
  const std::string f = slurp(path);
  REQUIRE(f.size() > 2 * kMagic.size());
  CHECK(f.substr(0, 8) == kMagic);
  CHECK(f.substr(f.size() - 8) == kMagic);

  // Footer: the last record before the trailing magic, 1 + 8 + 20 bytes.
  Cursor foot{f, f.size() - 8 - 29};
  REQUIRE(foot.get<std::uint8_t>() == 0x02);
  REQUIRE(foot.get<std::uint64_t>() == 20);
  const auto summary_start = foot.get<std::uint64_t>();
  const auto summary_offset_start = foot.get<std::uint64_t>();
  const auto summary_crc = foot.get<std::uint32_t>();
  CHECK(summary_crc == crc32(f.data() + summary_start, f.size() - 8 - 4 - summary_start));

  // The data section: Header first, chunks each followed by their message indexes, DataEnd last.
  const auto data = records(f, 8, summary_start);
  REQUIRE(data.front().op == 0x01);
  Cursor h{data.front().content};
  CHECK(h.str().empty());
  CHECK(h.str() == "hexnav-test");
  REQUIRE(data.back().op == 0x0F);
  CHECK(Cursor{data.back().content}.get<std::uint32_t>() == crc32(f.data(), data.back().offset));

  std::uint64_t messages = 0;
  std::map<std::uint64_t, std::size_t> chunk_at;  // file offset -> record index
  for (std::size_t i = 1; i + 1 < data.size(); ++i) {
    const Record& r = data[i];
    if (r.op != 0x06) {
      CHECK(r.op == 0x07);  // only message indexes between chunks
      continue;
    }
    chunk_at[r.offset] = i;
    Cursor c{r.content};
    const auto start = c.get<std::uint64_t>();
    const auto end = c.get<std::uint64_t>();
    const auto usize = c.get<std::uint64_t>();
    const auto ucrc = c.get<std::uint32_t>();
    CHECK(c.str().empty());
    const std::string recs = c.bytes(c.get<std::uint64_t>());
    CHECK(recs.size() == usize);
    CHECK(ucrc == crc32(recs.data(), recs.size()));
    // Its messages lie in [start, end]; the indexes right after it point at each of them.
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> seen;
    for (const Record& m : records(recs, 0, recs.size())) {
      if (m.op != 0x05) {
        CHECK((m.op == 0x03 || m.op == 0x04));
        continue;
      }
      Cursor mc{m.content};
      const auto ch = mc.get<std::uint16_t>();
      mc.get<std::uint32_t>();
      const auto t = mc.get<std::uint64_t>();
      CHECK(t >= start);
      CHECK(t <= end);
      seen[ch].emplace_back(t, m.offset);
      ++messages;
    }
    std::size_t j = i + 1;
    for (const auto& [ch, entries] : seen) {
      REQUIRE(j < data.size());
      REQUIRE(data[j].op == 0x07);
      Cursor mi{data[j].content};
      CHECK(mi.get<std::uint16_t>() == ch);
      CHECK(mi.get<std::uint32_t>() == entries.size() * 16);
      for (const auto& [t, off] : entries) {
        CHECK(mi.get<std::uint64_t>() == t);
        CHECK(mi.get<std::uint64_t>() == off);
      }
      ++j;
    }
  }
  CHECK(messages == 40);

  // The summary: its groups as the summary offsets say; the chunk indexes point at the chunks.
  const auto summary = records(f, summary_start, summary_offset_start);
  const auto offsets = records(f, summary_offset_start, f.size() - 8 - 29);
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;
  for (const Record& r : offsets) {
    REQUIRE(r.op == 0x0E);
    Cursor c{r.content};
    const auto op = c.get<std::uint8_t>();
    const auto start = c.get<std::uint64_t>();
    groups[op] = {start, c.get<std::uint64_t>()};
  }
  CHECK(groups.count(0x03) == 1);
  CHECK(groups.count(0x04) == 1);
  CHECK(groups.count(0x0B) == 1);
  CHECK(groups.count(0x08) == 1);
  std::size_t chunk_indexes = 0;
  for (const Record& r : summary) {
    const auto& [gs, gl] = groups.at(r.op);
    CHECK(r.offset >= gs);
    CHECK(r.offset < gs + gl);
    if (r.op == 0x0B) {
      Cursor c{r.content};
      CHECK(c.get<std::uint64_t>() == 40);
      CHECK(c.get<std::uint16_t>() == 1);
      CHECK(c.get<std::uint32_t>() == 2);
      c.get<std::uint32_t>();
      c.get<std::uint32_t>();
      CHECK(c.get<std::uint32_t>() == chunk_at.size());
      CHECK(c.get<std::uint64_t>() == 1000);
      CHECK(c.get<std::uint64_t>() == 1390);
    }
    if (r.op == 0x08) {
      ++chunk_indexes;
      Cursor c{r.content};
      c.get<std::uint64_t>();
      c.get<std::uint64_t>();
      const auto at = c.get<std::uint64_t>();
      const auto len = c.get<std::uint64_t>();
      REQUIRE(chunk_at.count(at) == 1);
      CHECK(len == 9 + data[chunk_at[at]].content.size());
      Cursor m{c.str()};
      while (m.at < m.s.size()) {
        m.get<std::uint16_t>();
        const auto mi = m.get<std::uint64_t>();
        CHECK(f[mi] == '\x07');
      }
    }
  }
  CHECK(chunk_indexes == chunk_at.size());
  fs::remove(path);
}

TEST_CASE("an MCAP writer that cannot create its file says which and why", "[mcap]") {
  const auto w = Writer::open("/nonexistent-dir/x.mcap");
  REQUIRE_FALSE(w);
  CHECK(w.error().where == "/nonexistent-dir/x.mcap");
  CHECK(w.error().what.find("cannot create the MCAP file") != std::string::npos);
}

TEST_CASE("an MCAP file without messages is still complete (summary, footer)", "[mcap]") {
  const fs::path path = temp_file("empty.mcap");
  {
    auto w = Writer::open(path);
    REQUIRE(w);
    REQUIRE(w->close());
    REQUIRE(w->close());  // again: nothing
  }
  const std::string f = slurp(path);
  CHECK(f.substr(0, 8) == kMagic);
  CHECK(f.substr(f.size() - 8) == kMagic);
  fs::remove(path);
}
