// Internal to brep: a minimum s-t cut on a small undirected capacity graph (Edmonds-Karp), enough
// for the few hundred cells of an arrangement.
#pragma once
#include <algorithm>
#include <deque>
#include <limits>
#include <vector>

namespace c2c::detail {

class MinCut {
 public:
  explicit MinCut(int nodes) : adj_(nodes) {}
  // Capacity c in both directions between a and b (a directed arc when directed is set).
  void add(int a, int b, double c, bool directed = false) {
    if (c <= 0 || a == b) return;
    adj_[a].push_back(static_cast<int>(arcs_.size()));
    arcs_.push_back({b, c});
    adj_[b].push_back(static_cast<int>(arcs_.size()));
    arcs_.push_back({a, directed ? 0.0 : c});
  }
  // Value of the cut found by source_side.
  double flow() const { return flow_; }
  // Nodes on the source side of a minimum cut.
  std::vector<bool> source_side(int s, int t) {
    const int n = static_cast<int>(adj_.size());
    std::vector<int> pred(n);
    for (;;) {
      std::fill(pred.begin(), pred.end(), -1);
      std::deque<int> q{s};
      pred[s] = -2;
      while (!q.empty() && pred[t] == -1) {
        const int x = q.front();
        q.pop_front();
        for (int a : adj_[x])
          if (arcs_[a].cap > 1e-12 && pred[arcs_[a].to] == -1) {
            pred[arcs_[a].to] = a;
            q.push_back(arcs_[a].to);
          }
      }
      if (pred[t] == -1) break;
      double f = std::numeric_limits<double>::infinity();
      for (int x = t; x != s; x = arcs_[pred[x] ^ 1].to) f = std::min(f, arcs_[pred[x]].cap);
      for (int x = t; x != s; x = arcs_[pred[x] ^ 1].to) {
        arcs_[pred[x]].cap -= f;
        arcs_[pred[x] ^ 1].cap += f;
      }
      flow_ += f;
    }
    std::vector<bool> side(n);
    for (int i = 0; i < n; ++i) side[i] = pred[i] != -1;
    return side;
  }

 private:
  struct Arc {
    int to;
    double cap;
  };
  std::vector<std::vector<int>> adj_;
  std::vector<Arc> arcs_;
  double flow_ = 0;
};

}  // namespace c2c::detail
