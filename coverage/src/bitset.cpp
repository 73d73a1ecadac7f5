#include "vantage/coverage/bitset.hpp"

#include <bit>
#include <cassert>

namespace vantage::coverage {

namespace {

// The x86-64 baseline has no POPCNT instruction (std::popcount becomes a libgcc
// call per word, much slower), so the build stays portable and picks a version
// at run time: AVX-512 VPOPCNTDQ (8 words per instruction; GCC vectorises this
// loop at -O3), else POPCNT, else the generic one.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define VANTAGE_BITSET_X86 1
#endif

#ifdef VANTAGE_BITSET_X86
__attribute__((target_clones("popcnt", "default")))
#endif
size_t
CountAndWordsScalar(const uint64_t* a, const uint64_t* b, size_t n) {
  size_t c = 0;
  for (size_t i = 0; i < n; ++i)
    c += static_cast<size_t>(__builtin_popcountll(a[i] & b[i]));
  return c;
}

#ifdef VANTAGE_BITSET_X86
__attribute__((target("avx512f,avx512vpopcntdq"))) size_t CountAndWordsAvx512(
    const uint64_t* a, const uint64_t* b, size_t n) {
  size_t c = 0;
  for (size_t i = 0; i < n; ++i)
    c += static_cast<size_t>(__builtin_popcountll(a[i] & b[i]));
  return c;
}
#endif

using CountAndFn = size_t (*)(const uint64_t*, const uint64_t*, size_t);

CountAndFn PickCountAnd() {
#ifdef VANTAGE_BITSET_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vpopcntdq"))
    return CountAndWordsAvx512;
#endif
  return CountAndWordsScalar;
}

}  // namespace

size_t CountAndWords(const uint64_t* a, const uint64_t* b, size_t n) {
  static const CountAndFn fn = PickCountAnd();
  return fn(a, b, n);
}

Bitset::Bitset(size_t size_bits, bool value)
    : size_(size_bits), words_(WordsFor(size_bits), value ? ~uint64_t{0} : 0) {
  ClearPadding();
}

void Bitset::SetAll() {
  for (auto& w : words_) w = ~uint64_t{0};
  ClearPadding();
}

void Bitset::ResetAll() {
  for (auto& w : words_) w = 0;
}

void Bitset::ClearPadding() {
  if (size_ % 64 != 0 && !words_.empty())
    words_.back() &= (uint64_t{1} << (size_ % 64)) - 1;
}

size_t Bitset::Count() const {
  size_t c = 0;
  for (uint64_t w : words_) c += static_cast<size_t>(std::popcount(w));
  return c;
}

bool Bitset::any() const {
  for (uint64_t w : words_)
    if (w) return true;
  return false;
}

Bitset& Bitset::Or(const Bitset& o) {
  assert(o.size_ == size_);
  for (size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i];
  return *this;
}

Bitset& Bitset::And(const Bitset& o) {
  assert(o.size_ == size_);
  for (size_t i = 0; i < words_.size(); ++i) words_[i] &= o.words_[i];
  return *this;
}

Bitset& Bitset::AndNot(const Bitset& o) {
  assert(o.size_ == size_);
  for (size_t i = 0; i < words_.size(); ++i) words_[i] &= ~o.words_[i];
  return *this;
}

Bitset& Bitset::Flip() {
  for (auto& w : words_) w = ~w;
  ClearPadding();
  return *this;
}

size_t Bitset::CountAnd(const Bitset& o) const {
  assert(o.size_ == size_);
  return CountAndWords(words_.data(), o.words_.data(), words_.size());
}

size_t Bitset::CountAndNot(const Bitset& o) const {
  assert(o.size_ == size_);
  size_t c = 0;
  for (size_t i = 0; i < words_.size(); ++i)
    c += static_cast<size_t>(std::popcount(words_[i] & ~o.words_[i]));
  return c;
}

std::vector<size_t> Bitset::Indices() const {
  std::vector<size_t> out;
  out.reserve(Count());
  for (size_t wi = 0; wi < words_.size(); ++wi) {
    uint64_t w = words_[wi];
    while (w) {
      out.push_back(wi * 64 + static_cast<size_t>(std::countr_zero(w)));
      w &= w - 1;
    }
  }
  return out;
}

Bitset operator|(Bitset a, const Bitset& b) { return a.Or(b); }
Bitset operator&(Bitset a, const Bitset& b) { return a.And(b); }

}  // namespace vantage::coverage
