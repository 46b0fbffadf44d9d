#include "text/word_vectors.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include <fstream>
#include <numeric>

#include "core/error.h"
#include "core/file_util.h"
#include "text/word_fold.h"

namespace gesture::text {
namespace {

constexpr char kCacheMagic[4] = {'G', 'W', 'V', 'C'};
constexpr uint32_t kCacheVersion = 1;
constexpr uint32_t kMaxCacheDim = 65536;  // GloVe/word2vec use 50..300, BERT-size models up to 4096

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

template <typename T>
void AppendLe(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // the project targets little-endian hosts (x86-64, aarch64)
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

namespace {
struct OwnedTable {
  std::vector<uint32_t> offsets;
  std::string blob;
  std::vector<float> values;
};

// A read-only private mapping of a whole file; unmapped with the last WordVectors sharing it.
struct FileMapping {
  void* address = MAP_FAILED;
  size_t length = 0;
  FileMapping() = default;
  FileMapping(const FileMapping&) = delete;
  FileMapping& operator=(const FileMapping&) = delete;
  ~FileMapping() {
    if (address != MAP_FAILED) munmap(address, length);
  }
  const char* data() const { return static_cast<const char*>(address); }
};
}  // namespace

WordVectors::WordVectors(int dim, std::vector<std::string> words, std::vector<float> values) : dim_(dim) {
  if (dim <= 0 || values.size() != words.size() * static_cast<size_t>(dim))
    throw Error("embeddings.shape", "word vectors need dim > 0 and words * dim values; got dim " + std::to_string(dim) +
                                        ", " + std::to_string(words.size()) + " words, " +
                                        std::to_string(values.size()) + " values");
  std::vector<size_t> order(words.size());
  std::iota(order.begin(), order.end(), 0);
  // stable: among equal words the first occurrence comes first and is kept
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return words[a] < words[b]; });
  auto table = std::make_shared<OwnedTable>();
  table->offsets.push_back(0);
  const size_t d = static_cast<size_t>(dim);
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = order[k];
    if (k > 0 && words[i] == words[order[k - 1]]) continue;
    table->blob += words[i];
    table->offsets.push_back(static_cast<uint32_t>(table->blob.size()));
    table->values.insert(table->values.end(), values.begin() + static_cast<std::ptrdiff_t>(i * d),
                         values.begin() + static_cast<std::ptrdiff_t>((i + 1) * d));
  }
  count_ = table->offsets.size() - 1;
  offsets_ = table->offsets.data();
  blob_ = table->blob;
  values_ = table->values.data();
  storage_ = std::move(table);
}

const float* WordVectors::Find(std::string_view w) const {
  size_t lo = 0, hi = size();
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    const int c = word(mid).compare(w);
    if (c == 0) return vector(mid);
    if (c < 0) lo = mid + 1;
    else hi = mid;
  }
  return nullptr;
}

WordVectorFormat ParseWordVectorFormat(std::string_view name) {
  if (name == "gwvc") return WordVectorFormat::kCache;
  if (name == "word2vec-binary") return WordVectorFormat::kWord2VecBinary;
  if (name == "text") return WordVectorFormat::kText;
  throw Error("embeddings.format",
              "unknown word vector format '" + std::string(name) + "'; expected one of: gwvc, word2vec-binary, text");
}

WordVectors LoadWordVectors(const std::string& path, WordVectorFormat format) {
  switch (format) {
    case WordVectorFormat::kCache: return LoadVectorCache(path);
    case WordVectorFormat::kWord2VecBinary: return LoadWord2VecBinary(path);
    case WordVectorFormat::kText: return LoadTextVectors(path);
  }
  return {};
}

WordVectors LoadWord2VecBinary(const std::string& path) {
  const std::string data = ReadFile(path, kMaxDataFileBytes);
  size_t pos = data.find('\n');
  if (pos == std::string::npos)
    throw Error("embeddings.parse", "missing 'count dim' header line", {.file = path, .line = 1});
  long long count = 0, dim = 0;
  {
    const char* p = data.data();
    const char* end = data.data() + pos;
    while (p < end && IsSpace(*p)) ++p;
    auto r1 = std::from_chars(p, end, count);
    p = r1.ptr;
    while (p < end && IsSpace(*p)) ++p;
    auto r2 = std::from_chars(p, end, dim);
    if (r1.ec != std::errc() || r2.ec != std::errc() || count < 0 || dim <= 0)
      throw Error("embeddings.parse", "header must be 'count dim' with dim > 0", {.file = path, .line = 1});
  }
  ++pos;
  std::vector<std::string> words;
  std::vector<float> values;
  words.reserve(static_cast<size_t>(count));
  values.resize(static_cast<size_t>(count * dim));
  for (long long i = 0; i < count; ++i) {
    while (pos < data.size() && IsSpace(data[pos])) ++pos;  // the newline some writers put after each vector
    const size_t begin = pos;
    while (pos < data.size() && data[pos] != ' ') ++pos;
    const size_t bytes = static_cast<size_t>(dim) * sizeof(float);
    if (pos >= data.size() || pos == begin || data.size() - pos - 1 < bytes)
      throw Error("embeddings.parse",
                  "truncated at word " + std::to_string(i + 1) + " of " + std::to_string(count) + " (byte " +
                      std::to_string(begin) + ")",
                  {.file = path});
    words.emplace_back(data.substr(begin, pos - begin));
    ++pos;
    std::memcpy(values.data() + static_cast<size_t>(i * dim), data.data() + pos, bytes);
    pos += bytes;
  }
  return WordVectors(static_cast<int>(dim), std::move(words), std::move(values));
}

WordVectors LoadTextVectors(const std::string& path) {
  const std::string data = ReadFile(path, kMaxDataFileBytes);
  std::vector<std::string> words;
  std::vector<float> values;
  int dim = -1;
  int line_no = 0;
  size_t pos = 0;
  std::vector<float> row;
  while (pos < data.size()) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    ++line_no;
    const char* line_begin = data.data() + pos;
    const char* p = line_begin;
    const char* end = data.data() + eol;
    pos = eol + 1;
    while (p < end && IsSpace(*p)) ++p;
    if (p == end) continue;  // blank line
    const char* word_begin = p;
    while (p < end && !IsSpace(*p)) ++p;
    std::string_view word(word_begin, static_cast<size_t>(p - word_begin));
    row.clear();
    while (true) {
      while (p < end && IsSpace(*p)) ++p;
      if (p == end) break;
      float v = 0.0f;
      auto r = std::from_chars(p, end, v);
      if (r.ec != std::errc())
        throw Error("embeddings.parse", "expected a number after word '" + std::string(word) + "'",
                    {.file = path, .line = line_no, .column = static_cast<int>(p - line_begin) + 1});
      row.push_back(v);
      p = r.ptr;
    }
    // word2vec text: a first line "count dim" of two integers
    if (line_no == 1 && row.size() == 1 && word.find_first_not_of("0123456789") == std::string_view::npos &&
        row[0] == std::floor(row[0]) && row[0] > 0) {
      dim = static_cast<int>(row[0]);
      continue;
    }
    if (dim < 0) dim = static_cast<int>(row.size());
    if (dim == 0 || static_cast<int>(row.size()) != dim)
      throw Error("embeddings.shape",
                  "word '" + std::string(word) + "' has " + std::to_string(row.size()) + " values, expected " +
                      std::to_string(dim),
                  {.file = path, .line = line_no});
    words.emplace_back(word);
    values.insert(values.end(), row.begin(), row.end());
  }
  if (words.empty()) throw Error("embeddings.parse", "no word vectors found", {.file = path});
  return WordVectors(dim, std::move(words), std::move(values));
}

// GWVC layout (docs/embeddings.md): magic "GWVC", u32 version, u32 dim, u32 count, u64 blob bytes,
// u32 offsets[count + 1], blob (sorted words, concatenated), zero padding to a multiple of 4, f32 values.
void SaveVectorCache(const WordVectors& v, const std::string& path) {
  std::string out;
  const size_t value_count = v.size() * static_cast<size_t>(v.dim_);
  out.reserve(24 + (v.size() + 1) * 4 + v.blob_.size() + 4 + value_count * 4);
  out.append(kCacheMagic, 4);
  AppendLe<uint32_t>(out, kCacheVersion);
  AppendLe<uint32_t>(out, static_cast<uint32_t>(v.dim_));
  AppendLe<uint32_t>(out, static_cast<uint32_t>(v.size()));
  AppendLe<uint64_t>(out, v.blob_.size());
  for (size_t i = 0; i <= v.size() && v.offsets_ != nullptr; ++i) AppendLe<uint32_t>(out, v.offsets_[i]);
  if (v.offsets_ == nullptr) AppendLe<uint32_t>(out, 0);
  out += v.blob_;
  while (out.size() % 4 != 0) out += '\0';
  if (value_count > 0) out.append(reinterpret_cast<const char*>(v.values_), value_count * sizeof(float));
  WriteFileAtomic(path, out);
}

namespace {

// The fixed 24-byte GWVC header and the layout it implies (docs/embeddings.md).
struct CacheLayout {
  uint32_t dim = 0, count = 0;
  uint64_t blob_bytes = 0, offsets_bytes = 0, padded = 0;
};

CacheLayout ParseCacheHeader(const char* header, size_t available, uint64_t file_size, const std::string& path) {
  if (available < 24 || std::memcmp(header, kCacheMagic, 4) != 0)
    throw Error("embeddings.cache", "not a GWVC word vector cache (bad magic)", {.file = path});
  uint32_t version;
  CacheLayout c;
  std::memcpy(&version, header + 4, 4);
  std::memcpy(&c.dim, header + 8, 4);
  std::memcpy(&c.count, header + 12, 4);
  std::memcpy(&c.blob_bytes, header + 16, 8);
  if (version != kCacheVersion)
    throw Error("embeddings.cache", "unsupported GWVC version " + std::to_string(version) + " (expected 1)",
                {.file = path});
  // The caller sizes its buffers from dim (EmbedWord's output), so it is bounded even for a cache without words.
  if (c.dim == 0 || c.dim > kMaxCacheDim)
    throw Error("embeddings.cache",
                "dimension " + std::to_string(c.dim) + " outside 1.." + std::to_string(kMaxCacheDim),
                {.file = path, .field = "dim"});
  c.offsets_bytes = (uint64_t{c.count} + 1) * 4;
  // Every part must fit in the file before the sum is formed, so no size can wrap around.
  if (c.blob_bytes > file_size || c.offsets_bytes > file_size)
    throw Error("embeddings.cache", "file size " + std::to_string(file_size) + " is smaller than the header says",
                {.file = path});
  c.padded = (24 + c.offsets_bytes + c.blob_bytes + 3) / 4 * 4;
  const uint64_t expected = c.padded + uint64_t{c.count} * c.dim * 4;
  if (c.dim == 0 || expected != file_size)
    throw Error("embeddings.cache",
                "file size " + std::to_string(file_size) + " does not match header (expected " +
                    std::to_string(expected) + " bytes)",
                {.file = path});
  return c;
}

// offsets must start at 0, end at the blob size and be monotone, and words strictly ascending, or Find's binary
// search would be wrong. Monotonicity is checked for the whole table first: only then does every offset lie inside
// the blob (otherwise a cache with one offset past the blob throws std::out_of_range from the word compare).
void CheckCacheTable(const uint32_t* offsets, std::string_view blob, uint32_t count, const std::string& path) {
  if (offsets[0] != 0 || offsets[count] != blob.size())
    throw Error("embeddings.cache", "word offsets do not cover the word blob", {.file = path});
  for (uint32_t i = 0; i < count; ++i)
    if (offsets[i + 1] < offsets[i])
      throw Error("embeddings.cache", "word offsets decrease at entry " + std::to_string(i + 1), {.file = path});
  const std::string_view all(blob);
  for (uint32_t i = 1; i < count; ++i) {
    if (!(all.substr(offsets[i - 1], offsets[i] - offsets[i - 1]) <
          all.substr(offsets[i], offsets[i + 1] - offsets[i])))
      throw Error("embeddings.cache", "words are not strictly sorted at entry " + std::to_string(i), {.file = path});
  }
}

}  // namespace

// Maps the file instead of reading it: a 400k-word 100-d cache (140 MB) would otherwise cost about a second of
// copying at every start-up. The header and the word table are still validated in full (CheckCacheTable reads
// the offsets and words, a few MB); vector pages are read on first use.
WordVectors LoadVectorCache(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error("io.read", "cannot open word vector cache", {.file = path});
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw Error("io.read", "cannot read word vector cache (not a regular file)", {.file = path});
  }
  const uint64_t file_size = static_cast<uint64_t>(info.st_size);
  auto mapping = std::make_shared<FileMapping>();
  if (file_size > 0) {
    mapping->length = static_cast<size_t>(file_size);
    mapping->address = ::mmap(nullptr, mapping->length, PROT_READ, MAP_PRIVATE, fd, 0);
  }
  ::close(fd);
  if (file_size > 0 && mapping->address == MAP_FAILED)
    throw Error("io.read", "cannot map word vector cache", {.file = path});
  const char* bytes = file_size > 0 ? mapping->data() : "";
  const CacheLayout c = ParseCacheHeader(bytes, static_cast<size_t>(file_size), file_size, path);
  WordVectors v;
  v.dim_ = static_cast<int>(c.dim);
  v.count_ = c.count;
  v.offsets_ = reinterpret_cast<const uint32_t*>(bytes + 24);  // 4-aligned: the mapping is page-aligned
  v.blob_ = std::string_view(bytes + 24 + c.offsets_bytes, c.blob_bytes);
  v.values_ = reinterpret_cast<const float*>(bytes + c.padded);
  CheckCacheTable(v.offsets_, v.blob_, c.count, path);
  // look-ups touch a few vectors: no read-ahead of the whole matrix
  const uintptr_t page = static_cast<uintptr_t>(::sysconf(_SC_PAGESIZE));
  const uintptr_t begin = reinterpret_cast<uintptr_t>(v.values_) / page * page;
  const uintptr_t end = reinterpret_cast<uintptr_t>(bytes) + static_cast<uintptr_t>(file_size);
  if (file_size > 0 && end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_RANDOM);
  v.storage_ = std::move(mapping);
  return v;
}

WordVectors ParseVectorCache(std::string_view bytes, const std::string& path) {
  const CacheLayout c = ParseCacheHeader(bytes.data(), bytes.size(), bytes.size(), path);
  auto table = std::make_shared<OwnedTable>();
  table->offsets.resize(c.count + 1u);
  std::memcpy(table->offsets.data(), bytes.data() + 24, c.offsets_bytes);
  table->blob.assign(bytes.substr(24 + c.offsets_bytes, c.blob_bytes));
  table->values.resize(uint64_t{c.count} * c.dim);
  if (!table->values.empty()) std::memcpy(table->values.data(), bytes.data() + c.padded, table->values.size() * 4);
  CheckCacheTable(table->offsets.data(), table->blob, c.count, path);
  WordVectors v;
  v.dim_ = static_cast<int>(c.dim);
  v.count_ = c.count;
  v.offsets_ = table->offsets.data();
  v.blob_ = table->blob;
  v.values_ = table->values.data();
  v.storage_ = std::move(table);
  return v;
}

namespace {

bool AddIfFound(const WordVectors& vectors, std::string_view word, std::span<float> sum) {
  const float* v = vectors.Find(word);
  if (v == nullptr) return false;
  for (size_t k = 0; k < sum.size(); ++k) sum[k] += v[k];
  return true;
}

void Fill(std::span<float> out, float value) { std::fill(out.begin(), out.end(), value); }

// Steps 1-4 of the policy (word_vectors.h) for one form of the word.
WordLookup EmbedForm(const WordVectors& vectors, std::string_view w, std::span<float> out) {
  Fill(out, 0.0f);
  if (AddIfFound(vectors, w, out)) return WordLookup::kExact;
  if (w == "a" && AddIfFound(vectors, "an", out)) return WordLookup::kComposed;
  if (w == "i" && AddIfFound(vectors, "me", out)) return WordLookup::kComposed;

  std::vector<std::string> parts;
  auto ends_with = [&](std::string_view suffix) {
    return w.size() > suffix.size() && w.substr(w.size() - suffix.size()) == suffix;
  };
  if (ends_with("n't")) {
    std::string stem(w.substr(0, w.size() - 3));
    if (stem == "ca") stem = "can";
    if (stem == "wo") stem = "will";
    if (stem == "sha") stem = "shall";
    parts = {stem, "not"};
  } else if (const size_t apo = w.rfind('\''); apo != std::string_view::npos) {
    const std::string stem(w.substr(0, apo));
    const std::string_view suffix = w.substr(apo);
    if (suffix == "'re") parts = {stem, "are"};
    else if (suffix == "'ll") parts = {stem, "will"};
    else if (suffix == "'ve") parts = {stem, "have"};
    else if (suffix == "'d") parts = {stem, "would"};
    else if (suffix == "'m") parts = {stem == "i" ? "me" : stem, "am"};
    else if (suffix == "'s" || suffix == "'") parts = {stem};
  }
  if (parts.empty()) {
    // compounds: split at hyphens and apostrophes
    size_t begin = 0;
    for (size_t i = 0; i <= w.size(); ++i) {
      if (i == w.size() || w[i] == '-' || w[i] == '\'') {
        if (i > begin) parts.emplace_back(w.substr(begin, i - begin));
        begin = i + 1;
      }
    }
    if (parts.size() < 2) parts.clear();
  }
  int found = 0;
  for (const auto& part : parts) {
    if (part == "i") found += AddIfFound(vectors, "me", out);
    else found += AddIfFound(vectors, part, out);
  }
  if (found == 0) {
    Fill(out, 0.0f);
    return WordLookup::kMissing;
  }
  for (float& x : out) x /= static_cast<float>(found);
  return WordLookup::kComposed;
}

}  // namespace

WordLookup EmbedWord(const WordVectors& vectors, std::string_view w, std::span<float> out) {
  const WordLookup as_written = EmbedForm(vectors, w, out);
  if (as_written != WordLookup::kMissing || IsAscii(w)) return as_written;
  // step 5: Unicode forms, accents kept first ("café"), then without them ("cafe")
  const std::string lower = LowerWord(w), folded = FoldWord(w);
  const std::string forms[] = {lower, folded, StripAccents(lower), StripAccents(folded)};
  for (size_t i = 0; i < std::size(forms); ++i) {
    if (forms[i] == w || std::find(forms, forms + i, forms[i]) != forms + i) continue;  // tried already
    if (EmbedForm(vectors, forms[i], out) != WordLookup::kMissing) return WordLookup::kFolded;
  }
  Fill(out, 0.0f);
  return WordLookup::kMissing;
}

void AverageWithEmotion(std::span<const float> e_w, std::span<const float> e_emo, std::span<float> e_n) {
  if (e_w.size() != e_emo.size() || e_w.size() != e_n.size())
    throw Error("embeddings.shape", "emotion averaging needs equal sizes, got " + std::to_string(e_w.size()) + ", " +
                                        std::to_string(e_emo.size()) + ", " + std::to_string(e_n.size()));
  for (size_t k = 0; k < e_w.size(); ++k) e_n[k] = (e_w[k] + e_emo[k]) / 2.0f;
}

}  // namespace gesture::text
