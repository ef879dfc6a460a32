#include "ldl_factor.hpp"

#include <amd.h>
// ldl.h, unlike amd.h, declares its functions without C linkage for C++.
extern "C" {
#include <ldl.h>
}

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mrqp::sparse_detail {

namespace {

using MatrixMap = Eigen::Map<Eigen::MatrixXd>;
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd>;

// Amalgamation: a child supernode joins its parent when the explicit zeros this adds are at
// most this fraction of the entries it adds, and those of the merged block at most
// kMergedZeros of its entries. Rows of dense constraints (which AMD eliminates just before
// the variables they touch) pass; a bound row (one entry) does not join a large block.
constexpr double kChildZeros = 0.5;
constexpr double kMergedZeros = 0.25;
// Blocks up to this many columns merge regardless: their kernels cost mostly call overhead.
constexpr int kAlwaysMerge = 4;
// Panel width of the blocked dense factorization.
constexpr int kPanel = 32;

// LDLᵀ without pivoting of the leading m × k column block at f (column-major, leading
// dimension ld ≥ m): the k × k diagonal block is factorized and the rows below it are solved
// against it. Only the lower triangle is read or written.
bool denseLdl(double* f, int ld, int m, int k, double* d, double* scratch) {
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> a(f, m, k, Eigen::OuterStride<>(ld));
  for (int j0 = 0; j0 < k; j0 += kPanel) {
    const int jb = std::min(kPanel, k - j0);
    for (int j = j0; j < j0 + jb; ++j) {
      double* cj = f + static_cast<long>(j) * ld;
      const double dj = cj[j];
      if (dj == 0.0 || !std::isfinite(dj)) return false;
      d[j] = dj;
      for (int c = j + 1; c < j0 + jb; ++c) {
        const double l = cj[c] / dj;
        double* cc = f + static_cast<long>(c) * ld;
        for (int i = c; i < m; ++i) cc[i] -= l * cj[i];
      }
      const double inv = 1.0 / dj;
      for (int i = j + 1; i < m; ++i) cj[i] *= inv;
    }
    // Right-looking update of the remaining columns by the panel: A₂₂ −= L₂₁ D₁ L₂₁ᵀ, as
    // matrix products (the flops of a dense block are all here).
    const int t = j0 + jb;
    if (t < k) {
      MatrixMap w(scratch, k - t, jb);
      w.noalias() =
          a.block(t, j0, k - t, jb) * Eigen::Map<Eigen::VectorXd>(d + j0, jb).asDiagonal();
      a.block(t, t, k - t, k - t).triangularView<Eigen::Lower>() -=
          a.block(t, j0, k - t, jb) * w.transpose();
      if (m > k) a.block(k, t, m - k, k - t).noalias() -= a.block(k, j0, m - k, jb) * w.transpose();
    }
  }
  return true;
}

}  // namespace

void LdlSymbolic::permute(const UpperCsc& pattern) {
  const int nnz = pattern.colPtr[n_];
  std::vector<int>& pinv = pinv_;
  for (int k = 0; k < n_; ++k) pinv[perm_[k]] = k;
  // Structure of the upper triangle of P·A·Pᵀ (values go straight to the factor's storage,
  // placed by layout()). Entries that stay in their column are counted in a register:
  // incrementing one counter in memory per entry serializes the loop.
  colPtr_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) {
    const int pj = pinv[j];
    int own = 0;
    for (int p = pattern.colPtr[j]; p < pattern.colPtr[j + 1]; ++p) {
      const int pi = pinv[pattern.rowIdx[p]];
      if (pi <= pj)
        ++own;
      else
        ++colPtr_[pi + 1];
    }
    colPtr_[pj + 1] += own;
  }
  for (int j = 0; j < n_; ++j) colPtr_[j + 1] += colPtr_[j];
  std::vector<int>& next = next_;
  next.assign(colPtr_.begin(), colPtr_.end() - 1);
  rowIdx_.resize(nnz);
  for (int j = 0; j < n_; ++j) {
    const int pj = pinv[j];
    int q0 = next[pj];
    for (int p = pattern.colPtr[j]; p < pattern.colPtr[j + 1]; ++p) {
      const int pi = pinv[pattern.rowIdx[p]];
      if (pi <= pj)
        rowIdx_[q0++] = pi;
      else
        rowIdx_[next[pi]++] = pj;
    }
    next[pj] = q0;
  }
}

bool LdlSymbolic::analyze(const UpperCsc& pattern, const std::vector<int>* ordering) {
  n_ = pattern.n;
  perm_.resize(n_);
  pinv_.resize(n_);
  if (ordering != nullptr) {
    if (static_cast<int>(ordering->size()) != n_) return false;
    perm_ = *ordering;
  } else if (n_ > 0) {
    double control[AMD_CONTROL];
    double info[AMD_INFO];
    amd_defaults(control);
    // KKT rows of dense-ish constraints must not be postponed to the end as "dense": their
    // elimination order matters for the fill, and n is small enough for exact treatment.
    control[AMD_DENSE] = -1.0;
    int status =
        amd_order(n_, pattern.colPtr.data(), pattern.rowIdx.data(), perm_.data(), control, info);
    if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) return false;
  }
  permute(pattern);

  std::vector<int> lp(n_ + 1, 0);
  parent_.assign(n_, -1);
  lnz_.assign(n_, 0);
  flag_.assign(n_, 0);
  if (n_ > 0) {
    ldl_symbolic(n_, colPtr_.data(), rowIdx_.data(), lp.data(), parent_.data(), lnz_.data(),
                 flag_.data(), nullptr, nullptr);
  }

  // Postorder of the elimination tree, children by increasing column count: a chain child
  // (whose structure is its parent's plus the parent) comes right before its parent, so
  // chains stay contiguous, and large children are next to their parent for amalgamation.
  // A postorder is an equivalent ordering: same fill, same tree.
  std::vector<int> children(n_);
  std::iota(children.begin(), children.end(), 0);
  std::stable_sort(children.begin(), children.end(), [this](int a, int b) {
    if (parent_[a] != parent_[b]) return parent_[a] < parent_[b];
    return lnz_[a] < lnz_[b];
  });
  std::vector<int> childPtr(n_ + 2, 0);  // children of node v at childPtr[v + 1] (roots: 0)
  for (int v : children) ++childPtr[parent_[v] + 2];
  for (int v = 0; v <= n_; ++v) childPtr[v + 1] += childPtr[v];
  std::vector<int> post;
  post.reserve(n_);
  std::vector<std::pair<int, int>> stack;  // node, next child index
  for (int c = childPtr[0]; c < childPtr[1]; ++c) {
    stack.emplace_back(children[c], childPtr[children[c] + 1]);
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next < childPtr[v + 2]) {
        int child = children[next++];
        stack.emplace_back(child, childPtr[child + 1]);
      } else {
        post.push_back(v);
        stack.pop_back();
      }
    }
  }
  std::vector<int> inv(n_);
  for (int k = 0; k < n_; ++k) inv[post[k]] = k;
  std::vector<int> newPerm(n_), newParent(n_), newLnz(n_);
  for (int k = 0; k < n_; ++k) {
    newPerm[k] = perm_[post[k]];
    newParent[k] = parent_[post[k]] >= 0 ? inv[parent_[post[k]]] : -1;
    newLnz[k] = lnz_[post[k]];
  }
  perm_.swap(newPerm);
  parent_.swap(newParent);
  lnz_.swap(newLnz);
  permute(pattern);
  findSupernodes();
  for (int k = 0; k < n_; ++k) pinv_[perm_[k]] = k;
  layout(pattern);
  return true;
}

void LdlSymbolic::buildLower() {
  // Lower triangle by columns (the transpose of the permuted upper one).
  const int n = n_;
  lowPtr_.assign(n + 1, 0);
  lowRow_.resize(rowIdx_.size());
  for (int q = 0; q < static_cast<int>(rowIdx_.size()); ++q) ++lowPtr_[rowIdx_[q] + 1];
  for (int j = 0; j < n; ++j) lowPtr_[j + 1] += lowPtr_[j];
  next_.assign(lowPtr_.begin(), lowPtr_.end() - 1);
  for (int j = 0; j < n; ++j) {
    for (int q = colPtr_[j]; q < colPtr_[j + 1]; ++q) lowRow_[next_[rowIdx_[q]]++] = j;
  }
}

void LdlSymbolic::findSupernodes() {
  const int n = n_;
  // Fundamental supernodes, then amalgamation of each with the supernodes right before it
  // that are its children (in postorder, a node's last child precedes it).
  struct Block {
    int first, last;
    long real;  // structurally nonzero entries of L in the block (diagonal included)
  };
  std::vector<Block> blocks;
  auto entries = [this](int first, int last) {
    long k = last - first + 1;
    return k * (k + 1) / 2 + k * lnz_[last];
  };
  for (int j = 0; j < n; ++j) {
    bool extends = j > 0 && parent_[j - 1] == j && lnz_[j - 1] == lnz_[j] + 1;
    Block b{j, j, lnz_[j] + 1L};
    if (extends) {
      Block top = blocks.back();
      blocks.pop_back();
      b.first = top.first;
      b.real += top.real;
    }
    while (!blocks.empty()) {
      const Block& c = blocks.back();
      int p = parent_[c.last];
      if (c.last + 1 != b.first || p < b.first || p > b.last) break;
      long merged = entries(c.first, b.last);
      long zeros = merged - c.real - b.real;
      long added = merged - entries(b.first, b.last);
      int cols = b.last - c.first + 1;
      bool ok = cols <= kAlwaysMerge ||
                (zeros - (entries(b.first, b.last) - b.real) <= kChildZeros * added &&
                 zeros <= kMergedZeros * merged);
      if (!ok) break;
      b.first = c.first;
      b.real += c.real;
      blocks.pop_back();
    }
    // Only j itself may still extend b: pushing and popping keeps the code one loop.
    blocks.push_back(b);
  }

  const int ns = static_cast<int>(blocks.size());
  superFirst_.resize(ns + 1);
  for (int s = 0; s < ns; ++s) superFirst_[s] = blocks[s].first;
  superFirst_[ns] = n;
  owner_.resize(n);
  for (int s = 0; s < ns; ++s) {
    for (int j = superFirst_[s]; j < superFirst_[s + 1]; ++j) owner_[j] = s;
  }
  buildLower();

  // Row structure of each supernode below its columns: the rows of A below it and those of
  // its child supernodes.
  std::vector<int> childHead(ns, -1), childNext(ns, -1);
  for (int s = ns - 1; s >= 0; --s) {
    int p = parent_[superFirst_[s + 1] - 1];
    if (p >= 0) {
      int t = owner_[p];
      childNext[s] = childHead[t];
      childHead[t] = s;
    }
  }
  rowPtr_.assign(ns + 1, 0);
  superRows_.clear();
  flag_.assign(n, -1);
  maxRows_ = 0;
  for (int s = 0; s < ns; ++s) {
    const int last = superFirst_[s + 1] - 1;
    const auto begin = static_cast<long>(superRows_.size());
    auto add = [&](int i) {
      if (i > last && flag_[i] != s) {
        flag_[i] = s;
        superRows_.push_back(i);
      }
    };
    for (int j = superFirst_[s]; j <= last; ++j) {
      for (int p = lowPtr_[j]; p < lowPtr_[j + 1]; ++p) add(lowRow_[p]);
    }
    for (int c = childHead[s]; c >= 0; c = childNext[c]) {
      for (int p = rowPtr_[c]; p < rowPtr_[c + 1]; ++p) add(superRows_[p]);
    }
    std::sort(superRows_.begin() + begin, superRows_.end());
    rowPtr_[s + 1] = static_cast<int>(superRows_.size());
    maxRows_ = std::max(maxRows_, rowPtr_[s + 1] - rowPtr_[s]);
  }

  orderLeads(childHead, childNext);
}

void LdlSymbolic::orderLeads(const std::vector<int>& childHead, const std::vector<int>& childNext) {
  // Within a supernode the columns may be eliminated in any order (the block is a clique of
  // the filled graph, with a common structure below). Columns pairwise unconnected before
  // the block is eliminated go first: their pivots are independent, and eliminating them
  // is one matrix product (constraint rows of a dense block: the normal equations). Picked
  // greedily by increasing degree within the block; columns that a child's update connects
  // to another are not picked.
  const int n = n_;
  const int ns = numSupernodes();
  lead_.assign(ns, 1);
  std::vector<int> newIndex(n);
  std::iota(newIndex.begin(), newIndex.end(), 0);
  bool reordered = false;
  std::vector<int>& mark = flag_;
  mark.assign(n, -1);
  std::vector<int> cols, degree(n, 0), picked;
  for (int s = 0; s < ns; ++s) {
    const int first = superFirst_[s];
    const int last = superFirst_[s + 1] - 1;
    if (last == first) continue;
    for (int c = childHead[s]; c >= 0; c = childNext[c]) {
      int inside = 0;
      for (int p = rowPtr_[c]; p < rowPtr_[c + 1]; ++p) inside += superRows_[p] <= last;
      if (inside < 2) continue;
      for (int p = rowPtr_[c]; p < rowPtr_[c + 1] && superRows_[p] <= last; ++p) {
        mark[superRows_[p]] = s;  // connected by the child's update
      }
    }
    cols.clear();
    for (int j = first; j <= last; ++j) {
      int deg = 0;
      for (int q = colPtr_[j]; q < colPtr_[j + 1]; ++q)
        deg += rowIdx_[q] >= first && rowIdx_[q] != j;
      for (int p = lowPtr_[j]; p < lowPtr_[j + 1]; ++p)
        deg += lowRow_[p] <= last && lowRow_[p] != j;
      degree[j] = deg;
      cols.push_back(j);
    }
    std::stable_sort(cols.begin(), cols.end(), [&](int a, int b) { return degree[a] < degree[b]; });
    picked.clear();
    for (int j : cols) {
      if (mark[j] == s) continue;
      picked.push_back(j);
      mark[j] = s;
      for (int q = colPtr_[j]; q < colPtr_[j + 1]; ++q) {
        if (rowIdx_[q] >= first) mark[rowIdx_[q]] = s;
      }
      for (int p = lowPtr_[j]; p < lowPtr_[j + 1]; ++p) {
        if (lowRow_[p] <= last) mark[lowRow_[p]] = s;
      }
    }
    if (picked.size() < 2) continue;
    lead_[s] = static_cast<int>(picked.size());
    std::sort(picked.begin(), picked.end());
    int next = first;
    for (int j : picked) newIndex[j] = next++;
    for (std::size_t i = 0, j = first; j <= static_cast<std::size_t>(last); ++j) {
      if (i < picked.size() && picked[i] == static_cast<int>(j)) {
        ++i;
        continue;
      }
      newIndex[j] = next++;
    }
    for (int j = first; j <= last; ++j) reordered |= newIndex[j] != j;
  }
  if (!reordered) return;
  std::vector<int> newPerm(n);
  for (int j = 0; j < n; ++j) newPerm[newIndex[j]] = perm_[j];
  perm_.swap(newPerm);
  for (int s = 0; s < ns; ++s) {
    for (int p = rowPtr_[s]; p < rowPtr_[s + 1]; ++p) superRows_[p] = newIndex[superRows_[p]];
    std::sort(superRows_.begin() + rowPtr_[s], superRows_.begin() + rowPtr_[s + 1]);
  }
}

void LdlSymbolic::layout(const UpperCsc& pattern) {
  const int n = n_;
  const int ns = numSupernodes();
  superStart_.resize(ns + 1);
  storage_ = 0;
  for (int s = 0; s < ns; ++s) {
    superStart_[s] = storage_;
    long k = superFirst_[s + 1] - superFirst_[s];
    storage_ += k * (k + rowPtr_[s + 1] - rowPtr_[s]);
  }
  superStart_[ns] = storage_;

  // Position of every entry of the pattern in the supernodal storage, read through the final
  // order: entry (i, j), i ≥ j after permutation, lies in column j of L, in the supernode
  // owning j, at row i of its block or below it (found among the supernode's sorted rows).
  const int nnz = pattern.colPtr[n];
  entryPos_.resize(nnz);
  entryRow_.resize(nnz);
  entryCol_.resize(nnz);
  diagEntry_.resize(n);
  const int* rows = superRows_.data();
  for (int c = 0; c < n; ++c) {
    const int pc = pinv_[c];
    for (int p = pattern.colPtr[c]; p < pattern.colPtr[c + 1]; ++p) {
      const int pr = pinv_[pattern.rowIdx[p]];
      const int i = std::max(pr, pc);
      const int j = std::min(pr, pc);
      const int s = owner_[j];
      const int first = superFirst_[s];
      const int k = superFirst_[s + 1] - first;
      const long ld = k + rowPtr_[s + 1] - rowPtr_[s];
      long local = i - first;
      if (local >= k)
        local = k + (std::lower_bound(rows + rowPtr_[s], rows + rowPtr_[s + 1], i) -
                     (rows + rowPtr_[s]));
      entryPos_[p] = superStart_[s] + (j - first) * ld + local;
      entryRow_[p] = i;
      entryCol_[p] = j;
      if (i == j) diagEntry_[i] = p;
    }
  }
}

void LdlNumeric::prepare(const LdlSymbolic& s) {
  const int n = s.n_;
  ax_.resize(s.numEntries());
  l_.resize(s.storage_);
  d_.assign(n, 0.0);
  // Scratch of factorize(): the leading pivots' columns and their scaled copies, the panel
  // products of denseLdl(), and L_R·D of the update, whichever is largest. Sized tightly:
  // for a fresh solver the untouched pages of this buffer cost as much as its use.
  long scratch = kPanel;
  gatherRows_ = 0;
  for (int t = 0; t < s.numSupernodes(); ++t) {
    const long k = s.superFirst_[t + 1] - s.superFirst_[t];
    const long r = s.rowPtr_[t + 1] - s.rowPtr_[t];
    const long lead = s.lead_[t];
    const long rest = k - lead;
    if (rest > 0) scratch = std::max(scratch, lead * (k + r - lead + rest));
    scratch = std::max(scratch, rest * std::min<long>(kPanel, rest));
    scratch = std::max(scratch, r * k);
    gatherRows_ = std::max(gatherRows_, static_cast<int>(k + r - lead));
  }
  update_.resize(static_cast<std::size_t>(s.maxRows_) * s.maxRows_);
  scaled_.resize(scratch);
  decoupled_.assign(n, 0);
  work_.assign(n, 0.0);
  gather_.assign(gatherRows_, 0.0);
  map_.assign(n, 0);
  positive_ = 0;
}

bool LdlNumeric::factorize(const LdlSymbolic& s, double decoupleAbove) {
  const int n = s.n_;
  positive_ = 0;
  std::fill(l_.data(), l_.data() + l_.size(), 0.0);
  const bool decouple = decoupleAbove < std::numeric_limits<double>::infinity();
  anyDecoupled_ = decouple;
  if (decouple) {
    for (int j = 0; j < n; ++j) decoupled_[j] = std::abs(ax_[s.diagEntry_[j]]) >= decoupleAbove;
    for (std::size_t q = 0; q < ax_.size(); ++q) {
      const int i = s.entryRow_[q];
      const int j = s.entryCol_[q];
      if (i == j || !(decoupled_[i] || decoupled_[j])) l_[s.entryPos_[q]] = ax_[q];
    }
  } else {
    for (std::size_t q = 0; q < ax_.size(); ++q) l_[s.entryPos_[q]] = ax_[q];
  }
  const int ns = s.numSupernodes();
  int target = -1;
  for (int t = 0; t < ns; ++t) {
    const int first = s.superFirst_[t];
    const int k = s.superFirst_[t + 1] - first;
    const int r = s.rowPtr_[t + 1] - s.rowPtr_[t];
    const int m = k + r;
    const int lead = s.lead_[t];
    double* f = l_.data() + s.superStart_[t];
    double* d = d_.data() + first;
    // Independent leading pivots (constraint rows eliminated before their variables): one
    // matrix product updates the rest of the block with all of them, as forming the normal
    // equations would. Decoupled ones are exact zeros and left out of it.
    int used = 0;
    for (int i = 0; i < lead; ++i) {
      double* ci = f + static_cast<long>(i) * m;
      const double di = ci[i];
      if (di == 0.0 || !std::isfinite(di)) return false;
      d[i] = di;
      const double inv = 1.0 / di;
      for (int row = lead; row < m; ++row) ci[row] *= inv;
      if (lead < k && !(decouple && decoupled_[first + i])) {
        double* g = scaled_.data() + static_cast<long>(used) * (m - lead);
        std::copy(ci + lead, ci + m, g);
        ++used;
      }
    }
    if (used > 0) {
      MatrixMap g(scaled_.data(), m - lead, used);
      MatrixMap w(scaled_.data() + static_cast<long>(used) * (m - lead), k - lead, used);
      int c = 0;
      for (int i = 0; i < lead; ++i) {
        if (decouple && decoupled_[first + i]) continue;
        w.col(c) = g.col(c).head(k - lead) * d[i];
        ++c;
      }
      Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> a(f, m, k, Eigen::OuterStride<>(m));
      a.block(lead, lead, k - lead, k - lead).triangularView<Eigen::Lower>() -=
          g.topRows(k - lead) * w.transpose();
      if (r > 0) a.block(k, lead, r, k - lead).noalias() -= g.bottomRows(r) * w.transpose();
    }
    if (lead < k && !denseLdl(f + static_cast<long>(lead) * m + lead, m, m - lead, k - lead,
                              d + lead, scaled_.data())) {
      return false;
    }
    if (r == 0) continue;
    // The update −L_R D L_Rᵀ of the rows below, scattered into the supernodes owning them.
    ConstMatrixMap a(f, m, k);
    MatrixMap w(scaled_.data(), r, k);
    w.noalias() = a.bottomRows(r) * Eigen::Map<Eigen::VectorXd>(d_.data() + first, k).asDiagonal();
    MatrixMap u(update_.data(), r, r);
    u.triangularView<Eigen::Lower>() = a.bottomRows(r) * w.transpose();
    const int* rows = s.superRows_.data() + s.rowPtr_[t];
    target = -1;
    double* dst = nullptr;
    int ldT = 0;
    int firstT = 0;
    for (int i = 0; i < r; ++i) {
      const int col = rows[i];
      const int owner = s.owner_[col];
      if (owner != target) {
        target = owner;
        firstT = s.superFirst_[owner];
        const int kT = s.superFirst_[owner + 1] - firstT;
        ldT = kT + s.rowPtr_[owner + 1] - s.rowPtr_[owner];
        for (int j = 0; j < kT; ++j) map_[firstT + j] = j;
        for (int p = s.rowPtr_[owner]; p < s.rowPtr_[owner + 1]; ++p) {
          map_[s.superRows_[p]] = kT + p - s.rowPtr_[owner];
        }
        dst = l_.data() + s.superStart_[owner];
      }
      double* c = dst + static_cast<long>(col - firstT) * ldT;
      const double* uc = update_.data() + static_cast<long>(i) * r;
      for (int i2 = i; i2 < r; ++i2) c[map_[rows[i2]]] -= uc[i2];
    }
  }
  for (int k = 0; k < s.n_; ++k) positive_ += d_[k] > 0.0;
  return true;
}

namespace {

// Forward and backward substitution with the supernodal factor on the columns of x (already
// permuted). One right-hand side takes the vector kernels, several the matrix ones. The
// leading pivots of a supernode are independent (its diagonal block is the identity there),
// so they skip the triangular solve: their columns update the rest of the block by one
// product, and a column decoupled by the factorization (`decoupled`, or null) is all zeros
// and skipped.
template <class X>
void substitute(const LdlSymbolic& s, const std::vector<int>& superFirst,
                const std::vector<int>& rowPtr, const std::vector<int>& superRows,
                const std::vector<long>& superStart, const std::vector<int>& leads,
                const char* decoupled, const double* l, const double* d, double* gather, X& x,
                LdlNumeric::Half half) {
  constexpr bool kVector = X::ColsAtCompileTime == 1;
  const int count = static_cast<int>(x.cols());
  const int ns = s.numSupernodes();
  // Supernode t: pivots first.., k of them (the first `lead` independent, `rest` others),
  // and r rows below them.
  struct Block {
    int first, k, r, lead, rest;
    const int* rows;
  };
  auto blockOf = [&](int t) {
    const int first = superFirst[t];
    const int k = superFirst[t + 1] - first;
    return Block{
        first, k, rowPtr[t + 1] - rowPtr[t], leads[t], k - leads[t], superRows.data() + rowPtr[t]};
  };
  // The part of a step past the leads, for one or several right-hand sides alike (x's block
  // xj, the gathered g: the rest's rows first, then the rows below). Forward: the rest's
  // triangle is solved after the leads' update, and updates the rows below. Backward: the
  // rows below update the rest, whose triangle is then solved, and g takes its values for
  // the leads.
  auto forwardRest = [](const ConstMatrixMap& a, int k, int r, int lead, int rest, auto& xj,
                        auto& g) {
    if (rest == 0) return;
    auto xr = xj.bottomRows(rest);
    xr -= g.topRows(rest);
    if (rest > 1)
      a.block(lead, lead, rest, rest).template triangularView<Eigen::UnitLower>().solveInPlace(xr);
    if (r > 0) g.bottomRows(r).noalias() += a.block(k, lead, r, rest) * xr;
  };
  auto backwardRest = [](const ConstMatrixMap& a, int k, int r, int lead, int rest, auto& xj,
                         auto& g) {
    if (rest == 0) return;
    auto xr = xj.bottomRows(rest);
    if (r > 0) xr.noalias() -= a.block(k, lead, r, rest).transpose() * g.bottomRows(r);
    if (rest > 1)
      a.block(lead, lead, rest, rest)
          .transpose()
          .template triangularView<Eigen::UnitUpper>()
          .solveInPlace(xr);
    g.topRows(rest) = xr;
  };
  for (int t = 0; t < ns && half != LdlNumeric::Half::Upper; ++t) {
    const auto [first, k, r, lead, rest, rows] = blockOf(t);
    ConstMatrixMap a(l + superStart[t], k + r, k);
    auto xj = x.middleRows(first, k);
    // A block still zero stays so and updates nothing: sparse right-hand sides (border
    // columns of one row of K) only pay for the supernodes their entries reach.
    if ((xj.array() == 0.0).all()) continue;
    // g = the block's columns times their solved values, for the rows below the pivots
    // solved so far: first the leads' product over rows lead.., then the rest's over k..
    if constexpr (kVector) {
      Eigen::Map<Eigen::VectorXd> g(gather, rest + r);
      g.setZero();
      for (int i = 0; i < lead; ++i) {
        const double xi = xj[i];
        if (xi == 0.0 || (decoupled && decoupled[first + i])) continue;
        g.noalias() += xi * a.col(i).tail(rest + r);
      }
      forwardRest(a, k, r, lead, rest, xj, g);
      for (int i = 0; i < r; ++i) x[rows[i]] -= g[rest + i];
    } else {
      MatrixMap g(gather, rest + r, count);
      g.noalias() = a.block(lead, 0, rest + r, lead) * xj.topRows(lead);
      forwardRest(a, k, r, lead, rest, xj, g);
      for (int c = 0; c < count; ++c) {
        for (int i = 0; i < r; ++i) x(rows[i], c) -= g(rest + i, c);
      }
    }
  }
  if (half == LdlNumeric::Half::Lower) return;
  Eigen::Map<const Eigen::ArrayXd> dd(d, x.rows());
  for (int c = 0; c < count; ++c) x.col(c).array() /= dd;
  for (int t = ns - 1; t >= 0; --t) {
    const auto [first, k, r, lead, rest, rows] = blockOf(t);
    ConstMatrixMap a(l + superStart[t], k + r, k);
    auto xj = x.middleRows(first, k);
    // The rows below the block first, then the rest's triangle, then the leads, whose
    // columns reach both.
    if constexpr (kVector) {
      Eigen::Map<Eigen::VectorXd> g(gather, rest + r);
      for (int i = 0; i < r; ++i) g[rest + i] = x[rows[i]];
      backwardRest(a, k, r, lead, rest, xj, g);
      for (int i = 0; i < lead; ++i) {
        if (decoupled && decoupled[first + i]) continue;
        xj[i] -= a.col(i).tail(rest + r).dot(g);
      }
    } else {
      MatrixMap g(gather, rest + r, count);
      for (int c = 0; c < count; ++c) {
        for (int i = 0; i < r; ++i) g(rest + i, c) = x(rows[i], c);
      }
      backwardRest(a, k, r, lead, rest, xj, g);
      xj.topRows(lead).noalias() -= a.block(lead, 0, rest + r, lead).transpose() * g;
    }
  }
}

}  // namespace

void LdlNumeric::solve(const LdlSymbolic& s, double* rhs, int count, int stride, Half half) {
  const int n = s.n_;
  if (n == 0 || count <= 0) return;
  const auto need = static_cast<std::size_t>(n) * count;
  if (work_.size() < need) work_.resize(need);
  if (gather_.size() < static_cast<std::size_t>(gatherRows_) * count) {
    gather_.resize(static_cast<std::size_t>(gatherRows_) * count);
  }
  for (int c = 0; c < count; ++c) {
    const double* b = rhs + static_cast<long>(c) * stride;
    double* x = work_.data() + static_cast<long>(c) * n;
    for (int k = 0; k < n; ++k) x[k] = b[s.perm_[k]];
  }
  if (count == 1) {
    Eigen::Map<Eigen::VectorXd> x(work_.data(), n);
    substitute(s, s.superFirst_, s.rowPtr_, s.superRows_, s.superStart_, s.lead_,
               anyDecoupled_ ? decoupled_.data() : nullptr, l_.data(), d_.data(), gather_.data(), x,
               half);
  } else {
    MatrixMap x(work_.data(), n, count);
    substitute(s, s.superFirst_, s.rowPtr_, s.superRows_, s.superStart_, s.lead_,
               anyDecoupled_ ? decoupled_.data() : nullptr, l_.data(), d_.data(), gather_.data(), x,
               half);
  }
  for (int c = 0; c < count; ++c) {
    double* b = rhs + static_cast<long>(c) * stride;
    const double* xc = work_.data() + static_cast<long>(c) * n;
    for (int k = 0; k < n; ++k) b[s.perm_[k]] = xc[k];
  }
}

double LdlNumeric::pivot(const LdlSymbolic& s, int i) const {
  return d_[s.pinv_[i]];
}

}  // namespace mrqp::sparse_detail
