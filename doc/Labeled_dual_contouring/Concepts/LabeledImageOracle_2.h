// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgLabeledDualContouringConcepts
\cgalConcept

The concept `LabeledImageOracle_2` is the 2D counterpart of `LabeledImageOracle_3`, used by
`labeled_dual_contouring_2()`: a regular grid of labelled grid points (pixel centres) and the Hermite
data of each material change along a grid segment.

Grid point `(i,j)` is `origin() + (i*spacing()[0], j*spacing()[1])`.

\cgalHasModel `CGAL::Labeled_dual_contouring::Labeled_image_2<LabelType>`
\cgalHasModel `CGAL::Labeled_dual_contouring::Implicit_labeling_oracle_2<LabelingFunction, LabelType>`
*/
class LabeledImageOracle_2
{
public:
  /// \name Types
  /// @{

  /// An unsigned integral type of 8, 16 or 32 bits.
  typedef unspecified_type Label;

  /// @}

  /// \name Operations
  /// @{

  /// The number of grid points along x and y; each is at least 1.
  const std::array<std::size_t, 2>& dimensions() const;

  /// The distance between neighbouring grid points along each axis; each is positive.
  const std::array<double, 2>& spacing() const;

  /// The position of grid point (0,0).
  const std::array<double, 2>& origin() const;

  /// The material label of grid point (i,j).
  Label label(std::size_t i, std::size_t j) const;

  /// The Hermite data of the material change on the segment from grid point (i,j) to its neighbour
  /// along `axis` (0 or 1). \pre the two grid points exist and their labels differ.
  CGAL::Labeled_dual_contouring::Hermite_data<2> crossing(std::size_t i, std::size_t j, int axis) const;

  /// @}
};
