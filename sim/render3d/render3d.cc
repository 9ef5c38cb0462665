#include "sim/render3d/render3d.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "core/util/status_macros.h"
#include "opencv2/core.hpp"
#include "opencv2/imgproc.hpp"

namespace symbolizer::sim::render3d {
namespace {

constexpr float kPi = 3.14159265358979f;

Vec3 Add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 Sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 Scale(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
float Dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 Cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
float Length(Vec3 a) { return std::sqrt(Dot(a, a)); }
Vec3 Normalize(Vec3 a) {
  float l = Length(a);
  return l > 0 ? Scale(a, 1.0f / l) : a;
}

// q * v * q^-1 for a unit quaternion.
Vec3 Rotate(const std::array<float, 4>& q, Vec3 v) {
  Vec3 u{q[0], q[1], q[2]};
  float s = q[3];
  Vec3 t = Scale(Cross(u, v), 2.0f);
  return Add(Add(v, Scale(t, s)), Cross(u, t));
}

// A vertex in camera space: x right, y up, z forward (depth).
struct ViewVertex {
  float x, y, z;
};

struct Frame {
  int width, height;
  float focal;
  std::vector<float> inv_depth;  // 1/z; 0 = empty
  std::vector<uint8_t> rgb;
};

float Edge(float ax, float ay, float bx, float by, float px, float py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Rasterizes one camera-space triangle (all z >= near) with a flat colour.
void Raster(Frame& f, const ViewVertex& a, const ViewVertex& b, const ViewVertex& c, Rgb colour) {
  const float cx = f.width * 0.5f, cy = f.height * 0.5f;
  float sx[3], sy[3], iz[3];
  const ViewVertex* v[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    iz[i] = 1.0f / v[i]->z;
    sx[i] = cx + v[i]->x * iz[i] * f.focal;
    sy[i] = cy - v[i]->y * iz[i] * f.focal;
  }
  float area = Edge(sx[0], sy[0], sx[1], sy[1], sx[2], sy[2]);
  if (std::fabs(area) < 1e-9f) return;
  if (area < 0) {  // make the winding positive so all edge tests read ">= 0"
    std::swap(sx[1], sx[2]);
    std::swap(sy[1], sy[2]);
    std::swap(iz[1], iz[2]);
    area = -area;
  }
  int x0 = std::max(0, static_cast<int>(std::floor(std::min({sx[0], sx[1], sx[2]}))));
  int x1 = std::min(f.width - 1, static_cast<int>(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
  int y0 = std::max(0, static_cast<int>(std::floor(std::min({sy[0], sy[1], sy[2]}))));
  int y1 = std::min(f.height - 1, static_cast<int>(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
  if (x0 > x1 || y0 > y1) return;
  const float inv_area = 1.0f / area;
  // Edge functions are affine in (px, py): step them incrementally along each row.
  const float e0dx = -(sy[2] - sy[1]), e1dx = -(sy[0] - sy[2]), e2dx = -(sy[1] - sy[0]);
  for (int y = y0; y <= y1; ++y) {
    const float py = y + 0.5f, px0 = x0 + 0.5f;
    float w0 = Edge(sx[1], sy[1], sx[2], sy[2], px0, py);
    float w1 = Edge(sx[2], sy[2], sx[0], sy[0], px0, py);
    float w2 = Edge(sx[0], sy[0], sx[1], sy[1], px0, py);
    size_t idx = static_cast<size_t>(y) * f.width + x0;
    for (int x = x0; x <= x1; ++x, ++idx, w0 += e0dx, w1 += e1dx, w2 += e2dx) {
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      float z = (w0 * iz[0] + w1 * iz[1] + w2 * iz[2]) * inv_area;  // 1/z is affine on screen
      if (z <= f.inv_depth[idx]) continue;
      f.inv_depth[idx] = z;
      uint8_t* p = &f.rgb[idx * 3];
      p[0] = colour.r;
      p[1] = colour.g;
      p[2] = colour.b;
    }
  }
}

// Clips a triangle against z >= near (Sutherland-Hodgman) and rasterizes the remaining fan.
void ClipAndRaster(Frame& f, const ViewVertex (&tri)[3], float near_plane, Rgb colour) {
  ViewVertex poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const ViewVertex& p = tri[i];
    const ViewVertex& q = tri[(i + 1) % 3];
    bool pin = p.z >= near_plane, qin = q.z >= near_plane;
    if (pin) poly[n++] = p;
    if (pin != qin) {
      float t = (near_plane - p.z) / (q.z - p.z);
      poly[n++] = ViewVertex{p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t, near_plane};
    }
  }
  for (int i = 1; i + 1 < n; ++i) Raster(f, poly[0], poly[i], poly[i + 1], colour);
}

uint8_t Shade(uint8_t c, float k) {
  float v = c * k;
  return static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
}

}  // namespace

Mesh MakeBox(Vec3 h) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back({(i & 1) ? h.x : -h.x, (i & 2) ? h.y : -h.y, (i & 4) ? h.z : -h.z});
  }
  // Two CCW (seen from outside) triangles per face.
  const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

Mesh MakeCylinder(float radius, float half_height, int segments) {
  Mesh m;
  segments = std::max(segments, 3);
  for (int i = 0; i < segments; ++i) {
    float a = 2 * kPi * i / segments;
    float x = radius * std::cos(a), y = radius * std::sin(a);
    m.vertices.push_back({x, y, -half_height});
    m.vertices.push_back({x, y, half_height});
  }
  uint32_t bottom = m.vertices.size();
  m.vertices.push_back({0, 0, -half_height});
  uint32_t top = m.vertices.size();
  m.vertices.push_back({0, 0, half_height});
  for (int i = 0; i < segments; ++i) {
    uint32_t b0 = 2 * i, t0 = 2 * i + 1;
    uint32_t b1 = 2 * ((i + 1) % segments), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({top, t0, t1});
    m.triangles.push_back({bottom, b1, b0});
  }
  return m;
}

Mesh MakeEllipsoid(Vec3 r, int rings, int segments) {
  Mesh m;
  rings = std::max(rings, 2);
  segments = std::max(segments, 3);
  m.vertices.push_back({0, 0, -r.z});
  for (int i = 1; i < rings; ++i) {
    float phi = kPi * i / rings - kPi / 2;
    for (int j = 0; j < segments; ++j) {
      float th = 2 * kPi * j / segments;
      m.vertices.push_back({r.x * std::cos(phi) * std::cos(th), r.y * std::cos(phi) * std::sin(th),
                            r.z * std::sin(phi)});
    }
  }
  uint32_t top = m.vertices.size();
  m.vertices.push_back({0, 0, r.z});
  auto at = [&](int ring, int seg) { return 1 + (ring - 1) * segments + (seg % segments); };
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back(
        {0u, static_cast<uint32_t>(at(1, j + 1)), static_cast<uint32_t>(at(1, j))});
    m.triangles.push_back({top, static_cast<uint32_t>(at(rings - 1, j)),
                           static_cast<uint32_t>(at(rings - 1, j + 1))});
  }
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      uint32_t a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  }
  return m;
}

Mesh MakeVessel(float radius, float height, float wall, int segments) {
  Mesh m;
  segments = std::max(segments, 3);
  const float ri = std::max(radius - wall, 0.0f);
  // Rings: outer bottom, outer top, inner top, inner floor.
  for (int i = 0; i < segments; ++i) {
    float a = 2 * kPi * i / segments;
    float c = std::cos(a), s = std::sin(a);
    m.vertices.push_back({radius * c, radius * s, 0});
    m.vertices.push_back({radius * c, radius * s, height});
    m.vertices.push_back({ri * c, ri * s, height});
    m.vertices.push_back({ri * c, ri * s, wall});
  }
  uint32_t bottom = m.vertices.size();
  m.vertices.push_back({0, 0, 0});
  uint32_t floor = m.vertices.size();
  m.vertices.push_back({0, 0, wall});
  for (int i = 0; i < segments; ++i) {
    uint32_t k = 4 * i, n = 4 * ((i + 1) % segments);
    m.triangles.push_back({k, n, n + 1});  // outer wall
    m.triangles.push_back({k, n + 1, k + 1});
    m.triangles.push_back({k + 1, n + 1, n + 2});  // rim
    m.triangles.push_back({k + 1, n + 2, k + 2});
    m.triangles.push_back({k + 2, n + 2, n + 3});  // inner wall (faces the axis)
    m.triangles.push_back({k + 2, n + 3, k + 3});
    m.triangles.push_back({floor, k + 3, n + 3});  // inner floor
    m.triangles.push_back({bottom, n, k});         // underside
  }
  return m;
}

std::array<float, 4> YawQuaternion(float radians) {
  return {0, 0, std::sin(radians * 0.5f), std::cos(radians * 0.5f)};
}

absl::StatusOr<Image> Render(absl::Span<const Instance> scene, const Camera& camera,
                             const RenderSettings& settings) {
  if (settings.width <= 0 || settings.height <= 0 || settings.width > 4096 ||
      settings.height > 4096) {
    return absl::InvalidArgumentError(
        absl::StrCat("image size ", settings.width, "x", settings.height, " outside 1..4096"));
  }
  const Vec3 forward = Normalize(Sub(camera.target, camera.eye));
  Vec3 right = Cross(forward, camera.up);
  if (Length(forward) < 1e-6f || Length(right) < 1e-6f || !(camera.fov_y_deg > 1.0f) ||
      !(camera.fov_y_deg < 170.0f) || !(camera.near_plane > 0.0f)) {
    return absl::InvalidArgumentError(
        "degenerate camera: eye equals target, up is parallel to the view direction, or the "
        "field of view / near plane is out of range");
  }
  right = Normalize(right);
  const Vec3 up = Cross(right, forward);
  const int ss = settings.supersample ? 2 : 1;
  Frame f;
  f.width = settings.width * ss;
  f.height = settings.height * ss;
  f.focal = (f.height * 0.5f) / std::tan(camera.fov_y_deg * kPi / 360.0f);
  f.inv_depth.assign(static_cast<size_t>(f.width) * f.height, 0.0f);
  f.rgb.resize(static_cast<size_t>(f.width) * f.height * 3);
  for (size_t i = 0; i < f.inv_depth.size(); ++i) {
    f.rgb[3 * i] = settings.background.r;
    f.rgb[3 * i + 1] = settings.background.g;
    f.rgb[3 * i + 2] = settings.background.b;
  }
  const Vec3 to_light = Normalize(Scale(settings.light_direction, -1.0f));
  const float diffuse = 1.0f - settings.ambient;
  std::vector<Vec3> world;
  std::vector<ViewVertex> view;
  for (const Instance& inst : scene) {
    if (inst.mesh == nullptr) return absl::InvalidArgumentError("scene instance without a mesh");
    const Mesh& mesh = *inst.mesh;
    world.resize(mesh.vertices.size());
    view.resize(mesh.vertices.size());
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      world[i] = Add(Rotate(inst.pose.rotation, mesh.vertices[i]), inst.pose.position);
      Vec3 d = Sub(world[i], camera.eye);
      view[i] = ViewVertex{Dot(d, right), Dot(d, up), Dot(d, forward)};
    }
    for (const auto& t : mesh.triangles) {
      if (t[0] >= world.size() || t[1] >= world.size() || t[2] >= world.size()) {
        return absl::InvalidArgumentError("mesh triangle indexes a missing vertex");
      }
      const Vec3 &a = world[t[0]], &b = world[t[1]], &c = world[t[2]];
      Vec3 n = Cross(Sub(b, a), Sub(c, a));
      if (Dot(n, Sub(a, camera.eye)) >= 0) continue;  // back face
      n = Normalize(n);
      float k = settings.ambient + diffuse * std::max(0.0f, Dot(n, to_light));
      Rgb shaded{Shade(inst.colour.r, k), Shade(inst.colour.g, k), Shade(inst.colour.b, k)};
      const ViewVertex tri[3] = {view[t[0]], view[t[1]], view[t[2]]};
      if (tri[0].z < camera.near_plane && tri[1].z < camera.near_plane &&
          tri[2].z < camera.near_plane) {
        continue;
      }
      ClipAndRaster(f, tri, camera.near_plane, shaded);
    }
  }
  Image out;
  out.width = settings.width;
  out.height = settings.height;
  if (ss == 1) {
    out.rgb = std::move(f.rgb);
    return out;
  }
  out.rgb.resize(static_cast<size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y) {
    const uint8_t* r0 = &f.rgb[static_cast<size_t>(2 * y) * f.width * 3];
    const uint8_t* r1 = r0 + static_cast<size_t>(f.width) * 3;
    uint8_t* o = &out.rgb[static_cast<size_t>(y) * out.width * 3];
    for (int x = 0; x < out.width; ++x) {
      for (int ch = 0; ch < 3; ++ch) {
        int s = r0[6 * x + ch] + r0[6 * x + 3 + ch] + r1[6 * x + ch] + r1[6 * x + 3 + ch];
        o[3 * x + ch] = static_cast<uint8_t>((s + 2) / 4);
      }
    }
  }
  return out;
}

absl::StatusOr<EncodedImage> Encode(const Image& image, absl::string_view format) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return absl::InvalidArgumentError("image buffer does not match its size");
  }
  SYM_ASSIGN_OR_RETURN(const image::ImageFormat encoding, image::ParseImageFormat(format));
  // The codec wants BGR. Swapped by hand: cvtColor may fan out to OpenCV's thread pool.
  cv::Mat bgr(image.height, image.width, CV_8UC3);
  const uint8_t* src = image.rgb.data();
  uint8_t* dst = bgr.ptr<uint8_t>(0);
  for (size_t i = 0, n = image.rgb.size(); i < n; i += 3) {
    dst[i] = src[i + 2];
    dst[i + 1] = src[i + 1];
    dst[i + 2] = src[i];
  }
  EncodedImage out;
  SYM_ASSIGN_OR_RETURN(out.bytes, image::EncodeImage(bgr, encoding, {1, 90}));
  out.mime_type = std::string(image::MimeType(encoding));
  return out;
}

}  // namespace symbolizer::sim::render3d
