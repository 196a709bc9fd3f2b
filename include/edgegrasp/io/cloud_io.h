/**
 * \file cloud_io.h
 * \brief Loading organized PCD frames (any field layout with x, y, z) and writing
 * results atomically (temp file + rename: a failed run never leaves a half-written
 * file).
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/filters/organized_xyz.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
struct PCLPointCloud2;
}

namespace edgegrasp {
namespace io {

class OutputSet;

/** One organized frame as read from disk. */
struct Frame {
  std::string path;
  filters::OrganizedXYZ xyz;
  /** The `label` field (mOSD scheme) when the file has one. */
  bool has_labels = false;
  std::vector<std::uint32_t> labels;
  /** Packed 0x00RRGGBB colour when the file has rgb/rgba (pictures only, never
   * planning). */
  bool has_rgb = false;
  std::vector<std::uint32_t> rgb;
  /** The file's own cloud, every field, for writers that extend it. */
  std::shared_ptr<pcl::PCLPointCloud2> blob;
};

/** Read an organized PCD with edgegrasp's own reader (io/pcd_format.h; PCL's reader
 * never sees the file). Throws InputError naming the file on: missing, special or
 * unreadable file, a header outside the PCD v0.7 grammar, corrupt or truncated data,
 * no x/y/z float fields, height 1 (unorganized), or inf values. */
Frame
loadFrame(const std::string& path);

/** A 16-bit single-channel depth image (PNG or TIFF; 0 = no depth) turned into an
 * organized frame with `camera` (its intrinsics and depth_unit_m; the image must have
 * its size). Throws InputError naming the file: unreadable, not 16-bit single-channel
 * (a colour image), or of another size. */
Frame
loadDepthImage(const std::string& path, const CameraIntrinsics& camera);

/** True when `path` names a depth image (.png, .tif, .tiff) rather than a PCD file. */
bool
isDepthImagePath(const std::string& path);

/** The colour of `frame` (pictures only) from an 8-bit grey, BGR or BGRA image file
 * (PNG, JPEG, TIFF) registered to its depth: same size, pixel for pixel. Throws
 * InputError naming the file: unreadable, a 16-bit (depth) image, or another size. */
void
loadColourImage(const std::string& path, Frame& frame);

/** The colour image beside a depth image, by the RGB-D datasets' naming: "depth" (any
 * case) in the file name replaced by "color", "colour" or "rgb", as .png, .jpg, .jpeg,
 * .tif or .tiff
 * (TUM_depth.png → TUM_color.png, 000001-depth.png → 000001-color.png); empty when
 * there is none. */
std::string
colourBeside(const std::string& depth_path);

/** Write the depth of `xyz` as a 16-bit single-channel image (PNG, or TIFF for .tif /
 * .tiff) in units of camera.depth_unit_m, 0 where there is no depth or the depth does
 * not fit 16 bits; as one file of `set`. Returns how many valid depths did not fit.
 * loadDepthImage(path, camera) reads it back to the unit's quantization. */
std::size_t
writeDepthImage(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                const std::string& path, OutputSet& set);

/** The same from a whole PCD file held in memory; `name` is used in messages. */
Frame
frameFromPcd(const std::string& name, const char* bytes, std::size_t n);

/** Write `frame.blob` plus a uint32 field `edge_label` as binary PCD, atomically. */
void
saveWithEdgeLabels(const Frame& frame, const std::vector<std::uint32_t>& edge_labels,
                   const std::string& path);
/** The same, as one file of `set` (placed when the set is committed). */
void
saveWithEdgeLabels(const Frame& frame, const std::vector<std::uint32_t>& edge_labels,
                   const std::string& path, OutputSet& set);

/** Write an organized XYZ cloud (optionally with an mOSD `label` field) as binary PCD.
 */
void
saveOrganized(const filters::OrganizedXYZ& xyz,
              const std::vector<std::uint32_t>* labels, const std::string& path);
/** The same, as one file of `set`. */
void
saveOrganized(const filters::OrganizedXYZ& xyz,
              const std::vector<std::uint32_t>* labels, const std::string& path,
              OutputSet& set);

/** Write text to `path` atomically (io/output_files.h: special files and links are
 * refused, errors carry the system's reason). */
void
writeFileAtomic(const std::string& path, const std::string& content);

} // namespace io
} // namespace edgegrasp
