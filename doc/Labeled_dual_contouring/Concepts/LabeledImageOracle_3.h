// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgLabeledDualContouringConcepts
\cgalConcept

The concept `LabeledImageOracle_3` describes what `labeled_dual_contouring_3()` needs to know about
a material-labeled 3D image: a regular grid of grid points, each with a material label, and, for
every grid segment whose two ends have different labels, where the material change crosses the
segment and the unit normal of the interface there (the Hermite data that QEF minimizers use).
Nothing else is asked for: the algorithm never reads voxel memory directly.

Grid point `(i,j,k)`, `0 <= i < dimensions()[0]` etc., is the point
`origin() + (i*spacing()[0], j*spacing()[1], k*spacing()[2])`: for an image, the voxel centre.
Label `0` is the background (not meshed unless asked for); the value `0xFFFFFFFF`
(`outside_label`) is reserved by the algorithm and must not be used.

\cgalHasModel `CGAL::Labeled_dual_contouring::Labeled_image_3<LabelType>`
\cgalHasModel `CGAL::Labeled_dual_contouring::Image_3_oracle<VoxelType>`
\cgalHasModel `CGAL::Labeled_dual_contouring::Implicit_labeling_oracle_3<LabelingFunction, LabelType>`
*/
class LabeledImageOracle_3
{
public:
  /// \name Types
  /// @{

  /// An unsigned integral type of 8, 16 or 32 bits.
  typedef unspecified_type Label;

  /// @}

  /// \name Operations
  /// @{

  /// The number of grid points along x, y and z; each is at least 1.
  const std::array<std::size_t, 3>& dimensions() const;

  /// The distance between neighbouring grid points along each axis; each is positive.
  const std::array<double, 3>& spacing() const;

  /// The position of grid point (0,0,0).
  const std::array<double, 3>& origin() const;

  /// The material label of grid point (i,j,k).
  Label label(std::size_t i, std::size_t j, std::size_t k) const;

  /// The Hermite data of the material change on the segment from grid point (i,j,k) to its
  /// neighbour along `axis` (0, 1 or 2): the parameter `t` in (0,1) of the crossing point and the
  /// unit normal of the interface, pointing from the material of (i,j,k) to the other.
  /// \pre the two grid points exist and their labels differ.
  CGAL::Labeled_dual_contouring::Hermite_data<3>
  crossing(std::size_t i, std::size_t j, std::size_t k, int axis) const;

  /// @}
};
