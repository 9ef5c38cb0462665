// A small headless 3D software rasterizer for the physics worlds: triangle meshes placed by
// pose, a pinhole look-at camera, a float z-buffer, flat Lambert shading with one directional
// light plus ambient, near-plane clipping and optional 2x2 supersampling. It is a pure function
// of its inputs (no GL context, no thread affinity), so any worker thread can render any state
// and the same scene always gives the same pixels. OpenCV is used only to encode PNG / JPEG.
#ifndef SYMBOLIZER_SIM_RENDER3D_RENDER3D_H_
#define SYMBOLIZER_SIM_RENDER3D_RENDER3D_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace symbolizer::sim::render3d {

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// Triangles index `vertices` counter-clockwise when seen from outside (back faces are culled).
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
};

// Axis-aligned box centred at the origin.
Mesh MakeBox(Vec3 half_extents);
// Cylinder along z, centred at the origin, `segments` facets around.
Mesh MakeCylinder(float radius, float half_height, int segments = 24);
// UV sphere centred at the origin, optionally stretched per axis (an ellipsoid).
Mesh MakeEllipsoid(Vec3 radii, int rings = 8, int segments = 16);
// Open-topped cylindrical vessel (pot, braiser body): wall, rim and floor of `wall` thickness.
Mesh MakeVessel(float radius, float height, float wall, int segments = 24);

// A rigid pose: translation plus unit quaternion (x, y, z, w).
struct Pose {
  Vec3 position;
  std::array<float, 4> rotation = {0, 0, 0, 1};
};

struct Instance {
  const Mesh* mesh = nullptr;  // borrowed; must outlive the Render call
  Pose pose;
  Rgb colour;
};

struct Camera {
  Vec3 eye{0.0f, -1.0f, 1.0f};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 0, 1};
  float fov_y_deg = 45.0f;
  float near_plane = 0.01f;
};

struct RenderSettings {
  int width = 480;
  int height = 480;
  bool supersample = false;  // 2x2 supersampling with box downsampling
  // Direction the light travels (need not be unit): from above, behind the default camera.
  Vec3 light_direction{0.35f, 0.6f, -1.0f};
  float ambient = 0.4f;  // share of the colour lit without the light
  Rgb background{200, 210, 225};
};

// Row-major RGB, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;

  Rgb At(int x, int y) const {
    const uint8_t* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
    return Rgb{p[0], p[1], p[2]};
  }
};

// INVALID_ARGUMENT for a non-positive or absurd size (> 4096), a degenerate camera or a null mesh.
absl::StatusOr<Image> Render(absl::Span<const Instance> scene, const Camera& camera,
                             const RenderSettings& settings);

struct EncodedImage {
  std::string bytes;
  std::string mime_type;  // "image/png" or "image/jpeg"
};

// Encodes as "png" (fast compression) or "jpeg"/"jpg" (quality 90). INVALID_ARGUMENT for another
// format, INTERNAL when the encoder fails.
absl::StatusOr<EncodedImage> Encode(const Image& image, absl::string_view format);

// The quaternion (x, y, z, w) of a rotation by `radians` about +z.
std::array<float, 4> YawQuaternion(float radians);

}  // namespace symbolizer::sim::render3d

#endif  // SYMBOLIZER_SIM_RENDER3D_RENDER3D_H_
