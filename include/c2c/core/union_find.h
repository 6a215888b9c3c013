// Disjoint sets of the ids 0..n-1 (linking roots, path halving): the faces of one surface, of one
// shell, of one class of related faces.
#pragma once
#include <cstddef>
#include <numeric>
#include <vector>

namespace c2c {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t size() const { return parent_.size(); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void join(int a, int b) { parent_[find(a)] = find(b); }  // the root of b's set becomes a's

 private:
  std::vector<int> parent_;
};

}  // namespace c2c
