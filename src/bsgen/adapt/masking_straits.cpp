#include "bsgen/adapt/masking_detail.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>

namespace bsgen::masking_detail {
namespace {

/// First (component-before, body) key whose wet active triangles lie in two components now: returns the key and the
/// first component; {−1, −1} when none.
struct Split {
  std::int64_t key = -1;
  int comp = -1;
};
Split find_split(const Topo& tp, const std::vector<std::uint8_t>& active, const std::vector<int>& before,
                 const std::vector<int>& body, const std::vector<int>& comp, int num_bodies) {
  int num_before = 0;
  for (int t = 0; t < tp.nt; ++t)
    num_before = std::max(num_before, before[t] + 1);
  const std::int64_t keys = static_cast<std::int64_t>(num_before) * num_bodies;
  if (keys <= (std::int64_t{1} << 22)) { // a flat table: the map's lookups were most of a strait check's time
    std::vector<int> first(static_cast<std::size_t>(keys), -1);
    for (int t = 0; t < tp.nt; ++t) {
      if (!active[t] || body[t] < 0 || before[t] < 0) continue;
      const std::int64_t key = static_cast<std::int64_t>(before[t]) * num_bodies + body[t];
      int& f = first[static_cast<std::size_t>(key)];
      if (f < 0)
        f = comp[t];
      else if (f != comp[t])
        return {key, f};
    }
    return {};
  }
  std::map<std::int64_t, int> first;
  for (int t = 0; t < tp.nt; ++t) {
    if (!active[t] || body[t] < 0 || before[t] < 0) continue;
    const std::int64_t key = static_cast<std::int64_t>(before[t]) * num_bodies + body[t];
    auto [it, inserted] = first.emplace(key, comp[t]);
    if (!inserted && it->second != comp[t]) return {key, it->second};
  }
  return {};
}

} // namespace

int Masker::reconnect(const std::vector<int>& sources, const std::vector<int>& comp,
                      const std::vector<std::uint8_t>& target, const std::vector<int>& before, int K) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  for (int t : sources) {
    dist[t] = 0.0;
    touched.push_back(t);
    pq.emplace(0.0, t);
  }
  int found = -1;
  while (!pq.empty()) {
    const auto [d, t] = pq.top();
    pq.pop();
    if (d > dist[t]) continue;
    if (active[t] && comp[t] >= 0 && target[comp[t]]) {
      found = t;
      break;
    }
    for (int k = 0; k < 3; ++k) {
      const int n = tp.nbr[t][k];
      if (n < 0) continue;
      double c;
      if (active[n])
        c = 0.0;
      else if (just[n] && before[n] == K && may_unmask(n) && (!closure() || edge_ok(t, k)))
        c = 1.0 + 4.0 * frac[n];
      else
        continue;
      if (d + c < dist[n]) {
        if (dist[n] == std::numeric_limits<double>::infinity()) touched.push_back(n);
        dist[n] = d + c;
        pred[n] = t;
        pq.emplace(d + c, n);
      }
    }
  }
  int restored = 0;
  if (found >= 0) {
    std::vector<int> chain;
    for (int t = found; t >= 0; t = pred[t])
      if (!active[t]) chain.push_back(t);
    for (const int t : chain)
      active[t] = 1;
    // A conflict between two triangles of the chain that are not consecutive on it (the search checked each step
    // against the active set only): the chain would join what the input keeps apart, so it is not taken.
    const bool clean =
        !closure() || std::none_of(chain.begin(), chain.end(), [&](int t) { return conflicts_with_active(t); });
    for (const int t : chain) {
      if (!clean) {
        active[t] = 0;
        continue;
      }
      locked[t] = 1;
      just[t] = 0;
      ++restored;
    }
  }
  for (int t : touched) {
    dist[t] = std::numeric_limits<double>::infinity();
    pred[t] = -1;
  }
  touched.clear();
  return restored;
}

int Masker::restore(const std::vector<int>& before) {
  if (dist.empty()) {
    dist.assign(tp.nt, std::numeric_limits<double>::infinity());
    pred.assign(tp.nt, -1);
  }
  int restored = 0;
  std::vector<int> comp;
  for (;;) {
    const int nc = components(tp, active, comp);
    std::vector<std::pair<std::int64_t, int>> pairs; // (key, component) of wet active triangles
    for (int t = 0; t < tp.nt; ++t)
      if (active[t] && body[t] >= 0 && before[t] >= 0) {
        const std::pair<std::int64_t, int> p{static_cast<std::int64_t>(before[t]) * num_bodies + body[t], comp[t]};
        // Neighbouring indices mostly share their pair: skipping repeats shrinks the sort from all wet triangles
        // to a few per component (the same set after sort + unique).
        if (pairs.empty() || pairs.back() != p) pairs.push_back(p);
      }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    bool any_split = false;
    for (std::size_t i = 0; i < pairs.size();) {
      std::size_t j = i;
      while (j < pairs.size() && pairs[j].first == pairs[i].first)
        ++j;
      if (j - i > 1) {
        any_split = true;
        break;
      }
      i = j;
    }
    if (!any_split) break;
    // Triangles per component (CSR) for the sources.
    std::vector<int> coff(nc + 1, 0), clist;
    for (int t = 0; t < tp.nt; ++t)
      if (comp[t] >= 0) ++coff[comp[t] + 1];
    for (int c = 0; c < nc; ++c)
      coff[c + 1] += coff[c];
    clist.resize(coff[nc]);
    {
      std::vector<int> fill(coff.begin(), coff.end() - 1);
      for (int t = 0; t < tp.nt; ++t)
        if (comp[t] >= 0) clist[fill[comp[t]]++] = t;
    }
    int round = 0;
    std::vector<std::uint8_t> target(nc, 0);
    for (std::size_t i = 0; i < pairs.size();) {
      std::size_t j = i;
      while (j < pairs.size() && pairs[j].first == pairs[i].first)
        ++j;
      if (j - i > 1) {
        const int K = static_cast<int>(pairs[i].first / num_bodies);
        std::size_t largest = i;
        for (std::size_t k = i + 1; k < j; ++k)
          if (coff[pairs[k].second + 1] - coff[pairs[k].second] >
              coff[pairs[largest].second + 1] - coff[pairs[largest].second])
            largest = k;
        for (std::size_t k = i; k < j; ++k) {
          if (k == largest) continue;
          const int src = pairs[k].second;
          for (std::size_t q = i; q < j; ++q)
            target[pairs[q].second] = q != k;
          const std::vector<int> sources(clist.begin() + coff[src], clist.begin() + coff[src + 1]);
          round += reconnect(sources, comp, target, before, K);
          for (std::size_t q = i; q < j; ++q)
            target[pairs[q].second] = 0;
        }
      }
      i = j;
    }
    restored += round;
    if (round == 0) break; // nothing joinable (cannot happen: the just-masked triangles of K reconnect K)
  }
  // Either exit leaves `comp` labelling the current active set (no split, or nothing changed in the last round).
  current_components = std::move(comp);
  components_current = true;
  return restored;
}

int Masker::apply(const std::vector<int>& to_mask) {
  const bool changes = std::any_of(to_mask.begin(), to_mask.end(), [&](int t) { return active[t] && !locked[t]; });
  if (!changes) return 0;
  std::vector<int> before;
  if (opt.keep_straits) {
    if (components_current)
      before = std::move(current_components);
    else
      components(tp, active, before);
    components_current = false;
  }
  int masked = 0;
  for (int t : to_mask)
    if (active[t] && !locked[t]) {
      active[t] = 0;
      just[t] = 1;
      ++masked;
    }
  int restored = 0;
  if (opt.keep_straits && masked > 0) restored = restore(before);
  restored_total += restored;
  for (int t : to_mask)
    just[t] = 0;
  return masked - restored;
}

bool Masker::splits(const std::vector<int>& before) const {
  std::vector<int> comp;
  components(tp, active, comp);
  return find_split(tp, active, before, body, comp, num_bodies).key >= 0;
}

// Every remaining triangle of a component that lost triangles reaches one of the active neighbours of the dropped
// ones, so their connection is the whole condition. A bounded search decides most cases locally; beyond the bound the
// global component comparison decides (a component count per non-manifold vertex made masking quadratic:
// Mediterranean N_B = 2000, a fifth of the adaptation time).
bool Masker::stays_connected(const std::vector<int>& dropped) {
  std::vector<int> seeds;
  for (int t : dropped)
    for (int n : tp.nbr[t])
      if (n >= 0 && active[n]) seeds.push_back(n);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  if (seeds.size() <= 1) return true;
  if (mark.empty()) mark.assign(tp.nt, 0);
  // Breadth first: the other seeds are usually a few triangles away around v (a depth-first walk wandered off and
  // hit the bound, and the global fallback was most of rule 4's time).
  std::vector<int> visited{seeds[0]};
  mark[seeds[0]] = 1;
  std::size_t found = 0; // seeds reached
  const auto is_seed = [&](int t) { return std::binary_search(seeds.begin(), seeds.end(), t); };
  found += 1;
  constexpr std::size_t limit = 4096;
  for (std::size_t head = 0; head < visited.size() && found < seeds.size() && visited.size() < limit; ++head) {
    const int t = visited[head];
    for (int n : tp.nbr[t])
      if (n >= 0 && active[n] && !mark[n]) {
        mark[n] = 1;
        visited.push_back(n);
        if (is_seed(n)) ++found;
      }
  }
  for (int t : visited)
    mark[t] = 0;
  if (found == seeds.size()) return true;
  // Undecided locally (or truly split): the exact comparison against the components before the drop.
  for (int t : dropped)
    active[t] = 1;
  std::vector<int> before;
  components(tp, active, before);
  for (int t : dropped)
    active[t] = 0;
  return !splits(before);
}

} // namespace bsgen::masking_detail
