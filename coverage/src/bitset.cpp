#include "vantage/coverage/bitset.hpp"

#include <bit>
#include <cassert>

namespace vantage::coverage {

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
  size_t c = 0;
  for (size_t i = 0; i < words_.size(); ++i)
    c += static_cast<size_t>(std::popcount(words_[i] & o.words_[i]));
  return c;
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
