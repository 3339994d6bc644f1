#pragma once

// Private to rteb::voronoi: an exact Euclidean distance transform with nearest-site labels on a
// padded grid, plus incremental updates by a raise/lower wavefront (Lau, Sprunk and Burgard,
// IROS 2010). Used twice by DistanceMap: once with the obstacles as sites (d_obs), once with the
// Voronoi cells as sites (d_vor).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

// Hot loops are compiled twice (rteb/core/cpu_dispatch.hpp) and chosen at run time (HasAvx2).
#include "rteb/core/cpu_dispatch.hpp"

namespace rteb {
namespace voronoi_internal {

/// Test hook: when set, the portable loops run even where AVX2 is available (so that the tests
/// compare both on one machine). Not thread-safe; set it only while no map is being built.
inline bool& ForcePortableKernels() {
  static bool force = false;
  return force;
}

/// True when the AVX2 loops are to be used: the CPU has AVX2 and the portable ones are not forced.
inline bool HasAvx2() { return CpuHasAvx2() && !ForcePortableKernels(); }

/// Coordinates of a site cell in unpadded grid coordinates (-1 and width/height are the ring).
struct Label {
  std::int16_t x;
  std::int16_t y;
};

inline constexpr std::int16_t kNoLabel = std::numeric_limits<std::int16_t>::min();
inline constexpr std::int32_t kInfSq = std::numeric_limits<std::int32_t>::max();
/// "No site in this column" in the column pass; far enough that |kNoRow - y| never wins and
/// y - kNoRow never overflows.
inline constexpr std::int32_t kNoRow = -(1 << 28);

/// Per-cell flag bits.
enum : std::uint8_t {
  kSite = 1,     // the cell is a site (obstacle / Voronoi cell)
  kRing = 2,     // the cell belongs to the padding ring around the grid
  kRaise = 4,    // pending raise in the wavefront
  kChanged = 8,  // already recorded in the changed list of the current propagation
  kFresh = 16,   // made a site since the last propagation
  kBorder = 32,  // queued as a border cell of the raised region in the current propagation
};

/// Squared distances (cells^2) and nearest-site labels of every cell of a width x height grid,
/// stored with a one-cell ring: padded index p = (y + 1) * stride + (x + 1), stride = width + 2.
/// Ring cells are never updated; when `ring_sites` they are permanent sites (an outer wall).
class SiteDistanceTransform {
 public:
  /// Resizes to a width x height grid without sites. `max_sqdist`: cells farther than this from
  /// every site get kInfSq and no label.
  void Reset(int width, int height, bool ring_sites, std::int64_t max_sqdist);

  int width() const { return width_; }
  int height() const { return height_; }
  int stride() const { return stride_; }
  std::size_t Pad(int x, int y) const {
    return static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(x + 1);
  }

  /// Sets the site flag of an inner cell without propagating (before FullBuild).
  void SetSiteFlag(std::size_t p, bool site) {
    flags_[p] = static_cast<std::uint8_t>(site ? (flags_[p] | kSite) : (flags_[p] & ~kSite));
  }
  bool IsSite(std::size_t p) const { return (flags_[p] & kSite) != 0; }

  /// Exact transform from the current site flags (Meijster et al. 2000, with labels): the column
  /// pass, then SolveRow for every row.
  void FullBuild();

  /// Like Reset, but only the ring is initialised: the caller must then write every inner cell's
  /// flags (mutable_flags_data) and solve every row (SolveRow), as FullBuild does. Keeps the
  /// buffers (no reallocation, no fill) when the size and options are unchanged.
  void PrepareFullBuild(int width, int height, bool ring_sites, std::int64_t max_sqdist);
  /// Row pass of the exact transform for row y. nearest_row[x] is the row of the nearest site in
  /// column x (ties to the smaller row), or kNoRow when the column has none; the wall ring's rows
  /// -1 and height() count when ring_sites. Writes the squared distances and labels of row y:
  /// the nearest site, ties to the smallest column, then (by the column pass) the smallest row.
  void SolveRow(int y, const std::int32_t* nearest_row);
  /// The row a full build starts the column pass with from above (-1 when the ring is a wall)
  /// and from below (height()).
  std::int32_t ColumnInitAbove() const { return ring_sites_ ? -1 : kNoRow; }
  std::int32_t ColumnInitBelow() const { return ring_sites_ ? height_ : kNoRow; }

  /// Makes an inner cell a site / removes it; effective after Propagate(). No-op when unchanged.
  void AddSite(int x, int y);
  void RemoveSite(int x, int y);
  /// Runs the wavefront. Appends to `changed` the padded index of every cell whose squared
  /// distance or label changed (each once); the caller must call ClearChangedFlags(*changed)
  /// after consuming it.
  void Propagate(std::vector<std::uint32_t>* changed);
  void ClearChangedFlags(const std::vector<std::uint32_t>& changed) {
    for (std::uint32_t p : changed) flags_[p] = static_cast<std::uint8_t>(flags_[p] & ~kChanged);
  }

  std::int32_t sqdist(std::size_t p) const { return sqdist_[p]; }
  Label label(std::size_t p) const { return label_[p]; }
  const std::int32_t* sqdist_data() const { return sqdist_.data(); }
  const Label* label_data() const { return label_.data(); }
  const std::uint8_t* flags_data() const { return flags_.data(); }
  std::uint8_t* mutable_flags_data() { return flags_.data(); }
  std::int32_t* mutable_sqdist_data() { return sqdist_.data(); }

 private:
  // A wavefront entry: cell p offered site `site` at squared distance key. When popped, p
  // propagates the site to its neighbours if it is still p's label (a lower entry), or passes it
  // through (see Offer) if p has a better one by then.
  struct Entry {
    std::int32_t key;
    std::uint32_t p;
    Label site;
  };
  void Push(std::int32_t key, std::uint32_t p, Label site);
  Entry Pop();
  void MarkChanged(std::uint32_t p, std::vector<std::uint32_t>* changed) {
    if ((flags_[p] & kChanged) == 0) {
      flags_[p] = static_cast<std::uint8_t>(flags_[p] | kChanged);
      changed->push_back(p);
    }
  }
  bool LabelIsSite(Label l) const {
    return l.x != kNoLabel && (flags_[Pad(l.x, l.y)] & kSite) != 0;
  }
  struct RaiseEntry {
    std::uint32_t p;
    Label site;  // the removed site whose cells are being raised (p's old label)
    bool pass;   // false: raise p; true: pass the raise of `site` through p
  };
  void RaiseScan(std::uint32_t p, Label r, bool pass, std::vector<std::uint32_t>* changed);
  bool MayPassRaise(std::uint32_t n, std::int64_t ax, std::int64_t ay, Label r, std::int64_t d) const;
  void Lower(std::uint32_t p, Label o, std::int64_t d_p, bool own, std::vector<std::uint32_t>* changed);
  void Offer(std::uint32_t n, std::int64_t ax, std::int64_t ay, Label o, std::int64_t d,
             std::vector<std::uint32_t>* changed);
  bool MayPassThrough(std::uint32_t n, std::int64_t ax, std::int64_t ay, Label o, std::int64_t d) const;
  bool FirstPassThrough(std::uint32_t n, Label o);
  void ClearPassThroughSet();
  // Sets the dimensions, the ring's kind and the distance cap; returns the padded cell count.
  std::size_t SetShape(int width, int height, bool ring_sites, std::int64_t max_sqdist);
  void InitRing();
  bool SolveRowWindowed(int y, const std::int32_t* nearest_row);
  void SolveRowEnvelope(int y, const std::int32_t* nearest_row);

  int width_ = 0;
  int height_ = 0;
  int stride_ = 2;
  bool ring_sites_ = false;
  std::int64_t max_sqdist_ = kInfSq;
  std::vector<std::int32_t> sqdist_;
  std::vector<Label> label_;
  std::vector<std::uint8_t> flags_;
  std::vector<Entry> heap_;                  // 4-ary min-heap on key
  std::vector<std::uint32_t> pending_;       // cells touched by AddSite/RemoveSite
  // (cell, site) pairs already passed through in the current Propagate (open addressing; empty
  // slots hold kEmptySlot), and the used slots, to clear them afterwards.
  static constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};
  std::vector<std::uint64_t> passed_;
  std::vector<std::uint32_t> passed_used_;
  int passed_shift_ = 64;
  std::vector<Entry> pass_stack_;         // sites to pass through cells (order-free)
  std::vector<RaiseEntry> raise_stack_;   // pending raise work of the current propagation
  std::vector<std::uint32_t> raised_;     // cells raised in the current propagation
  std::vector<std::uint32_t> border_;     // labelled cells next to raised ones
  // Scratch for FullBuild / SolveRow.
  std::vector<std::int32_t> column_site_row_;  // per inner cell: nearest site row at or above it
  std::vector<std::int32_t> column_below_;     // per column: nearest site row strictly below
  std::vector<std::int32_t> row_nearest_;      // per column: nearest site row of the current row
  std::vector<std::int32_t> key_row_;          // windowed row pass: packed keys per column, padded
  std::vector<std::int32_t> env_site_;
  std::vector<std::int32_t> env_start_;
  std::vector<std::int64_t> env_g2_;
  int offsets_[8] = {};
};

}  // namespace voronoi_internal
}  // namespace rteb
