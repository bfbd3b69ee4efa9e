// Runs a fuzz target without libFuzzer (the default g++ build, ctest label
// "fuzz"): every seed, then --runs inputs made from them by seeded random
// mutations (bit flips, interesting bytes, truncation, insertion, splice,
// duplication), so that a run is the same on every machine. Exit 0 when no
// input crashed, threw or broke an invariant (FUZZ_CHECK aborts).
//   stickies-fuzz-TARGET [--runs N] [--seed S] [--max-len L] [FILE...]
//   stickies-fuzz-TARGET --write-seeds DIR     (the corpus for scripts/fuzz)
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

using Bytes = std::string;

int runOne(const Bytes& in, const char* what, uint64_t index) {
  try {
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(in.data()), in.size());
  } catch (const std::exception& e) {
    std::cerr << "exception escaped on " << what << " " << index << " (" << in.size() << " bytes): " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "unknown exception escaped on " << what << " " << index << "\n";
    return 1;
  }
  return 0;
}

Bytes mutate(const std::vector<Bytes>& pool, std::mt19937_64& rng, size_t max_len) {
  auto pick = [&](size_t n) { return n == 0 ? size_t{0} : static_cast<size_t>(rng() % n); };
  Bytes b = pool[pick(pool.size())];
  static const uint8_t kInteresting[] = {0x00, 0x01, 0x7f, 0x80, 0xff, 0xfe, 0x20, 0x0a, 0x2c, 0x2e, 0x2d, 0x3a};
  const int steps = 1 + static_cast<int>(rng() % 4);
  for (int s = 0; s < steps; ++s) {
    switch (rng() % 8) {
      case 0:  // flip a bit
        if (!b.empty()) b[pick(b.size())] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1:  // an interesting byte
        if (!b.empty()) b[pick(b.size())] = static_cast<char>(kInteresting[pick(sizeof kInteresting)]);
        break;
      case 2:  // a random byte
        if (!b.empty()) b[pick(b.size())] = static_cast<char>(rng());
        break;
      case 3:  // truncate
        b.resize(pick(b.size() + 1));
        break;
      case 4: {  // insert bytes
        const size_t at = pick(b.size() + 1), n = 1 + pick(8);
        Bytes ins(n, '\0');
        for (char& c : ins) c = static_cast<char>(rng() % 3 == 0 ? kInteresting[pick(sizeof kInteresting)] : rng());
        b.insert(at, ins);
        break;
      }
      case 5: {  // splice: the head of this one, the tail of another
        const Bytes& o = pool[pick(pool.size())];
        b = b.substr(0, pick(b.size() + 1)) + o.substr(pick(o.size() + 1));
        break;
      }
      case 6: {  // duplicate a chunk (grows counts, lines, nesting)
        if (b.empty()) break;
        const size_t at = pick(b.size()), n = 1 + pick(std::min<size_t>(64, b.size() - at));
        b.insert(at, b.substr(at, n));
        break;
      }
      case 7: {  // overwrite 4 or 8 bytes with an extreme integer / float pattern
        if (b.size() < 8) break;
        static const uint64_t kWords[] = {0, ~0ull, 0x7fffffffffffffffull, 0x8000000000000000ull, 0x7ff8000000000000ull,
                                          0x7ff0000000000000ull, 0x000000007fffffffull, 0x0000000080000000ull};
        const uint64_t w = kWords[pick(std::size(kWords))];
        std::memcpy(b.data() + pick(b.size() - 7), &w, rng() % 2 ? 8 : 4);
        break;
      }
    }
  }
  if (b.size() > max_len) b.resize(max_len);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  uint64_t runs = 20000, seed = 1;
  size_t max_len = 1 << 20;
  std::string write_dir;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs") runs = std::stoull(next());
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--max-len") max_len = std::stoull(next());
    else if (a == "--write-seeds") write_dir = next();
    else if (!a.empty() && a[0] == '-') {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    } else files.push_back(a);
  }
  const std::vector<Bytes> seeds = stickies::fuzz::seeds();
  if (!write_dir.empty()) {
    std::filesystem::create_directories(write_dir);
    for (size_t i = 0; i < seeds.size(); ++i) {
      std::ofstream o(write_dir + "/seed_" + std::to_string(i), std::ios::binary);
      o << seeds[i];
    }
    std::cout << seeds.size() << " seeds written to " << write_dir << "\n";
    return 0;
  }
  int failures = 0;
  for (const std::string& f : files) {  // reproduce: the inputs given as files
    std::ifstream in(f, std::ios::binary);
    const Bytes b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    failures += runOne(b, f.c_str(), 0);
  }
  if (!files.empty()) return failures ? 1 : 0;
  std::vector<Bytes> pool = seeds;
  if (pool.empty()) pool.emplace_back();
  for (size_t i = 0; i < seeds.size(); ++i) failures += runOne(seeds[i], "seed", i);
  std::mt19937_64 rng(seed);
  for (uint64_t i = 0; i < runs && failures == 0; ++i) {
    Bytes b = mutate(pool, rng, max_len);
    failures += runOne(b, "mutation", i);
    // Keep some mutants as parents, so that changes accumulate (bounded pool).
    if (rng() % 16 == 0) {
      if (pool.size() < 256) pool.push_back(std::move(b));
      else if (seeds.size() < 256) pool[seeds.size() + rng() % (256 - seeds.size())] = std::move(b);
    }
  }
  std::cout << seeds.size() << " seeds + " << runs << " mutations, " << failures << " failures\n";
  return failures ? 1 : 0;
}
