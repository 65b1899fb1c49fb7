// The agglomeration measures of Wang & Chen (2012), Sect. 3, for a series of frames.
#pragma once

#include "frame.h"
#include "neighbours.h"
#include "volume.h"

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace sinter {

// How the compact's volume V in D/D0 = V0/V is measured.
enum class VolumeMethod {
  Gyration, // V ~ sqrt(det G) of the centres' gyration tensor (free compact)
  Hull,     // convex hull of the centres (free compact)
  Box       // simulation box (periodic compact)
};

struct AnalysisOptions {
  double cutoff_factor = 3; // neighbour cutoff r_c in units of the first frame's mean radius (paper: 3)
  VolumeMethod volume = VolumeMethod::Gyration;
  bool raw_variance = false; // variance of distances in dump length units instead of mean radii
  bool intersect = false;    // drop ids missing from a frame (or new in it) instead of failing
  // theta of the displacements left after removing the analysed particles' best rigid motion (translation
  // of their centroid and rotation), for compacts that turn or drift as a whole; free compacts only
  bool remove_rotation = false;
  bool particle_fields = false;
  unsigned threads = 1;
};

// One CSV row. NaN marks an undefined value.
struct FrameMetrics {
  std::int64_t step = 0;
  std::size_t n = 0; // particles analysed: present in the first frame and in this one
  double densification = 0;
  double variance = 0;
  double theta_mean_deg = 0;
  double coordination_mean = 0;
};

// Per-particle values of the analysed particles of one frame.
struct ParticleFields {
  std::vector<std::int64_t> id;
  std::vector<int> type; // empty without a type column
  std::vector<double> x, y, z, radius;
  std::vector<int> coordination;
  std::vector<double> displacement;    // 3 per particle, since the first frame
  std::vector<double> theta_deg;       // NaN where the angle is undefined
  std::vector<double> distance_change; // mean (r_ij - r_ij,0) over the initial neighbours; NaN if none
};

// Seconds spent in each analysis step (accumulated).
struct StepTimes {
  double ids = 0, volume = 0, variance = 0, theta = 0, coordination = 0, fields = 0;
};

// The positions of ids in a list of them (the reference): a table over the range of the ids when they
// are dense (LIGGGHTS numbers atoms 1..N), else a hash map.
class IdIndex {
public:
  static constexpr std::uint32_t kAbsent = UINT32_MAX;

  // Indexes ids[k] -> position[k] for k < n, a dense table on up to `threads` threads; returns the first
  // k whose id occurred before, if any (the index keeps the position of its first occurrence).
  std::optional<std::size_t> assign(const std::int64_t *ids, const std::uint32_t *position, std::size_t n,
                                    unsigned threads);
  // Indexes the ids first, first + 1, ... -> position[0], position[1], ..., which the index takes over.
  void assign_consecutive(std::int64_t first, UninitialisedVector<std::uint32_t> position);
  std::uint32_t find(std::int64_t id) const;

private:
  std::int64_t lowest_ = 0;
  UninitialisedVector<std::uint32_t> table_; // position of id lowest_ + k, when dense
  std::unordered_map<std::int64_t, std::uint32_t> map_;
};

// A frame's ids in its own order: a copy, or only the first when they count up by one from it (LIGGGHTS
// numbers atoms 1..N and writes them so with dump_modify sort id).
class FileIds {
public:
  void assign(const UninitialisedVector<std::int64_t> &ids, unsigned threads);
  std::int64_t operator[](std::size_t k) const;
  bool consecutive() const { return copy_.empty(); }
  std::int64_t first() const { return first_; }
  // Whether `ids` are these, in the same order.
  bool same(const UninitialisedVector<std::int64_t> &ids, unsigned threads) const;

private:
  std::int64_t first_ = 0;
  std::size_t size_ = 0;
  UninitialisedVector<std::int64_t> copy_; // empty when consecutive
};

class Analysis {
public:
  // The first frame fixes the reference: ids, positions, mean radius, centre, neighbour pairs, volume.
  Analysis(const Frame &first, const AnalysisOptions &options);

  FrameMetrics analyse(const Frame &frame, ParticleFields *fields, StepTimes &times);
  // analyse() of the first frame itself, the one the analysis was built from (unchanged), without the work
  // the reference has done: its positions are the reference's, no particle has moved, V = V0, and the
  // reference neighbours hold its contacts.
  FrameMetrics analyse_first(const Frame &first, ParticleFields *fields, StepTimes &times);

  double mean_radius() const { return mean_radius_; }
  const NeighbourLists &neighbours() const { return neighbours_; }
  // Searches for contact candidates so far: none while the reference neighbours provably hold every
  // overlapping pair, and a searched list is reused while it does.
  std::size_t neighbour_searches() const { return neighbour_searches_; }

private:
  static constexpr std::uint32_t kAbsent = IdIndex::kAbsent;

  // Pairs that may overlap, searched in an earlier frame when the reference neighbours stopped holding
  // every overlap, kept while they provably hold them (see still_holds_contacts in analysis.cpp).
  struct ContactCandidates {
    bool built = false;
    double reach = 0;                           // search radius: contact range + skin
    NeighbourLists lists;                       // gathered indices
    UninitialisedVector<std::uint32_t> members; // gathered_ at the search
    std::vector<double> x, y, z;                // positions at the search
    Gyration gyration;                          // of those positions
  };

  // `first`: the frame is the first frame (analyse_first).
  FrameMetrics analyse_frame(const Frame &frame, bool first, ParticleFields *fields, StepTimes &times);
  void gather(const Frame &frame);
  // Gathered index = reference index for every reference particle (reference_order_).
  void use_reference_slots();
  // Whether the reference neighbours hold every pair of this frame closer than contact_range.
  bool reference_holds_contacts(const Points &points, const Box *box, const Gyration &now,
                                double contact_range) const;
  // The contact candidates of this frame: the kept ones, or those of a new search.
  const NeighbourLists &candidates(const Frame &frame, const Points &points, const Box *box,
                                   const Gyration &now, double contact_range);
  // The gathered index of each analysed particle, in the first frame's order (made once for the frames
  // in the reference order); unless identity_order_, where the gathered order is that one.
  const UninitialisedVector<std::uint32_t> &gathered_in_first_order();
  // Writes the per-particle fields in the first frame's order: the read ones (ids, types, positions,
  // radii) from the gathered particles, the computed ones (`fields`' own, in the gathered order) moved.
  void in_first_frame_order(const Points &points, ParticleFields &fields);
  // `now`: the gyration of the points (read for VolumeMethod::Gyration).
  double volume(const Frame &frame, const Points &points, const Gyration &now) const;

  AnalysisOptions options_;
  // The first frame's particles in the order order_.
  struct Reference {
    UninitialisedVector<double> x, y, z, radius; // x, y, z with kSortedPadding entries beyond size()
    UninitialisedVector<int> type;               // empty without a type column
    std::optional<Box> box;
    std::size_t size() const { return radius.size(); }
    Points points() const { return {x.data(), y.data(), z.data(), size()}; }
  };

  Reference reference_;
  UninitialisedVector<std::uint32_t> order_; // first-frame index of each reference particle
  bool identity_order_ = false;              // order_[r] == r
  FileIds file_ids_;                         // the first frame's ids in its own order
  UninitialisedVector<double> file_radius_;  // and its radii, unless all are equal_radius_
  std::optional<double> equal_radius_;       // the radius of every particle of the first frame
  IdIndex index_of_id_;                      // id -> reference index
  double mean_radius_ = 0;
  double cutoff_ = 0;         // r_c of the reference neighbours
  double distance_scale_ = 1; // variance units per length: 1 / mean radius, or 1 with raw_variance
  Gyration gyration0_;        // of the first frame
  NeighbourLists neighbours_; // reference indices, r_ij < r_c in the first frame
  double distance_shift_ = 0; // near their mean distance in the first frame (in variance units)
  double volume0_ = 0;

  // The current frame restricted to reference particles, in reference order.
  // The frame's ids are the first frame's in its order: every reference particle is there, and the gathered
  // index is the reference index.
  bool reference_order_ = false;
  UninitialisedVector<std::uint32_t> slot_;       // reference index -> gathered index or kAbsent
  UninitialisedVector<std::uint32_t> gathered_;   // gathered index -> reference index
  UninitialisedVector<double> gx_, gy_, gz_, gr_; // storage, unless the frame's own arrays serve
  Points current_; // the gathered positions (the frame's own when it is in the order of the reference)
  const double *radius_ = nullptr; // and radii

  // Storage for the per-particle fields, kept from frame to frame: in_first_frame_order swaps it with the
  // fields' own; the contact counts of each thread but the first.
  struct FieldScratch {
    std::vector<int> integer;
    std::vector<double> real, vector;
    std::vector<std::vector<int>> contacts;
  };
  FieldScratch field_scratch_;
  UninitialisedVector<std::uint32_t> first_order_; // gathered_in_first_order()
  bool first_order_of_reference_ = false;          // first_order_ is that of the reference order

  ContactCandidates candidates_;
  std::size_t neighbour_searches_ = 0;
};

} // namespace sinter
