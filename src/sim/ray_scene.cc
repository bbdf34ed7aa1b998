#include "dep/sim/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kTile = 4;  // 4x4 pixels = one 16-ray packet

// Corner i of a box has (bit0 -> x, bit1 -> y, bit2 -> z) set for max.
Vec3 boxCorner(const Aabb& b, int i) {
  return {(i & 1) ? b.max.x() : b.min.x(), (i & 2) ? b.max.y() : b.min.y(),
          (i & 4) ? b.max.z() : b.min.z()};
}

// The 12 edges of a box as pairs of corner indices.
constexpr std::array<std::array<int, 2>, 12> kBoxEdges = {{{0, 1},
                                                           {2, 3},
                                                           {4, 5},
                                                           {6, 7},
                                                           {0, 2},
                                                           {1, 3},
                                                           {4, 6},
                                                           {5, 7},
                                                           {0, 4},
                                                           {1, 5},
                                                           {2, 6},
                                                           {3, 7}}};

// The 12 triangles of a box over its corners (winding is irrelevant: double-sided).
constexpr std::array<std::array<unsigned, 3>, 12> kBoxTriangles = {{{0, 2, 3},
                                                                    {0, 3, 1},
                                                                    {4, 5, 7},
                                                                    {4, 7, 6},
                                                                    {0, 1, 5},
                                                                    {0, 5, 4},
                                                                    {2, 6, 7},
                                                                    {2, 7, 3},
                                                                    {0, 4, 6},
                                                                    {0, 6, 2},
                                                                    {1, 3, 7},
                                                                    {1, 7, 5}}};

Vec3 closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// Closest distance between segments [p1, q1] and [p2, q2] (either may be a point).
double segmentSegmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1;
  const Vec3 d2 = q2 - p2;
  const Vec3 r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kTiny = 1e-300;
  double s = 0.0;
  double t = 0.0;
  if (a <= kTiny && e <= kTiny) return r.norm();
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      // Parallel segments: any s works as a start; t and then s are re-clamped below.
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

struct Triangle {
  Vec3 a, b, c;
};

}  // namespace

bool triangleIntersectsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  if (box.empty()) return false;
  const Vec3 centre = box.center();
  const Vec3 h = 0.5 * (box.max - box.min);
  const Vec3 v0 = a - centre;
  const Vec3 v1 = b - centre;
  const Vec3 v2 = c - centre;
  // Box face normals: the triangle's bounding box against the box.
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > h[k]) return false;
    if (std::max({v0[k], v1[k], v2[k]}) < -h[k]) return false;
  }
  // Triangle normal (skipped when degenerate: then the edge axes below suffice).
  const Vec3 e0 = v1 - v0;
  const Vec3 e1 = v2 - v1;
  const Vec3 e2 = v0 - v2;
  const Vec3 n = e0.cross(-e2);
  {
    const double r = h.dot(n.cwiseAbs());
    if (std::abs(n.dot(v0)) > r) return false;
  }
  // Cross products of the box axes with the triangle edges.
  const std::array<Vec3, 3> edges = {e0, e1, e2};
  for (const Vec3& e : edges) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 axis = Vec3::Unit(k).cross(e);
      const double p0 = axis.dot(v0);
      const double p1 = axis.dot(v1);
      const double p2 = axis.dot(v2);
      const double r = h.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const double area2 = ab.cross(ac).squaredNorm();
  const double scale = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (!(area2 > 1e-24 * scale * scale)) {
    // Degenerate (a segment or a point): the closest of the three edges.
    Vec3 best = closestOnSegment(p, a, b);
    for (const Vec3& q : {closestOnSegment(p, b, c), closestOnSegment(p, c, a)}) {
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
    return best;
  }
  // Voronoi regions of the vertices, then of the edges, else the interior (barycentric).
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double inv = 1.0 / (va + vb + vc);
  return a + (vb * inv) * ab + (vc * inv) * ac;
}

double boxTriangleDistance(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  if (box.empty()) return kInf;
  if (triangleIntersectsBox(a, b, c, box)) return 0.0;
  // Disjoint convex polytopes: a closest pair is vertex-body or edge-edge.
  double best = std::min({box.distance(a), box.distance(b), box.distance(c)});
  std::array<Vec3, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[i] = boxCorner(box, i);
    best = std::min(best, (closestPointOnTriangle(corners[i], a, b, c) - corners[i]).norm());
  }
  const std::array<std::array<Vec3, 2>, 3> tri_edges = {{{a, b}, {b, c}, {c, a}}};
  for (const auto& e : kBoxEdges) {
    for (const auto& t : tri_edges) {
      best = std::min(best, segmentSegmentDistance(corners[e[0]], corners[e[1]], t[0], t[1]));
    }
  }
  return best;
}

struct RayScene::Impl {
  TriangleMesh mesh;
  RTCDevice device = nullptr;
  RTCScene static_scene = nullptr;
  RTCScene dynamic_scene = nullptr;
  RTCGeometry dynamic_geometry = nullptr;  // owned by dynamic_scene
  unsigned dynamic_capacity = 0;           // boxes the dynamic vertex buffer holds
  std::vector<Aabb> boxes;                 // as given
  std::vector<Aabb> live_boxes;            // the non-empty ones, in the dynamic scene

  Triangle triangle(unsigned i) const {
    const auto& t = mesh.triangles[i];
    return {mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
            mesh.vertices[t[2]].cast<double>()};
  }

  ~Impl() {
    if (dynamic_scene) rtcReleaseScene(dynamic_scene);
    if (static_scene) rtcReleaseScene(static_scene);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* what) const {
    const RTCError err = rtcGetDeviceError(device);
    if (err != RTC_ERROR_NONE) {
      throw std::runtime_error(std::string("Embree error ") + std::to_string(err) + " in " + what);
    }
  }
};

RayScene::RayScene(const TriangleMesh& static_mesh) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.mesh = static_mesh;
  // One thread: the simulator owns one core; the BVH build is a one-off.
  im.device = rtcNewDevice("threads=1");
  if (!im.device) throw std::runtime_error("Embree: cannot create a device");
  im.static_scene = rtcNewScene(im.device);
  rtcSetSceneBuildQuality(im.static_scene, RTC_BUILD_QUALITY_HIGH);
  // Robust traversal: no rays slipping between triangles that share an edge.
  rtcSetSceneFlags(im.static_scene, RTC_SCENE_FLAG_ROBUST);
  if (!im.mesh.empty()) {
    RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          im.mesh.vertices.size()));
    for (std::size_t i = 0; i < im.mesh.vertices.size(); ++i) {
      v[3 * i + 0] = im.mesh.vertices[i].x();
      v[3 * i + 1] = im.mesh.vertices[i].y();
      v[3 * i + 2] = im.mesh.vertices[i].z();
    }
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), im.mesh.triangles.size()));
    for (std::size_t i = 0; i < im.mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = im.mesh.triangles[i][k];
    }
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(im.static_scene, geom, 0);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(im.static_scene);
  im.check("building the static scene");
}

RayScene::~RayScene() = default;

const TriangleMesh& RayScene::staticMesh() const { return impl_->mesh; }

const std::vector<Aabb>& RayScene::dynamicBoxes() const { return impl_->boxes; }

void RayScene::setDynamicBoxes(const std::vector<Aabb>& boxes) {
  Impl& im = *impl_;
  im.boxes = boxes;
  im.live_boxes.clear();
  for (const Aabb& b : boxes) {
    if (!b.empty()) im.live_boxes.push_back(b);
  }
  const auto n = static_cast<unsigned>(im.live_boxes.size());
  if (n == 0) {
    if (im.dynamic_scene) rtcReleaseScene(im.dynamic_scene);
    im.dynamic_scene = nullptr;
    im.dynamic_geometry = nullptr;
    im.dynamic_capacity = 0;
    return;
  }
  // Same count as before: refit the vertex buffer in place; otherwise a fresh small scene.
  if (!im.dynamic_scene || n != im.dynamic_capacity) {
    if (im.dynamic_scene) rtcReleaseScene(im.dynamic_scene);
    im.dynamic_scene = rtcNewScene(im.device);
    rtcSetSceneBuildQuality(im.dynamic_scene, RTC_BUILD_QUALITY_LOW);
    rtcSetSceneFlags(im.dynamic_scene, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                            8u * n);
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 12u * n));
    for (unsigned b = 0; b < n; ++b) {
      for (unsigned t = 0; t < 12; ++t) {
        for (int k = 0; k < 3; ++k) idx[3 * (12 * b + t) + k] = 8 * b + kBoxTriangles[t][k];
      }
    }
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_REFIT);
    rtcAttachGeometryByID(im.dynamic_scene, geom, 0);
    rtcReleaseGeometry(geom);
    im.dynamic_geometry = geom;
    im.dynamic_capacity = n;
  }
  auto* v =
      static_cast<float*>(rtcGetGeometryBufferData(im.dynamic_geometry, RTC_BUFFER_TYPE_VERTEX, 0));
  for (unsigned b = 0; b < n; ++b) {
    for (int i = 0; i < 8; ++i) {
      const Vec3 c = boxCorner(im.live_boxes[b], i);
      for (int k = 0; k < 3; ++k) v[3 * (8 * b + i) + k] = static_cast<float>(c[k]);
    }
  }
  rtcUpdateGeometryBuffer(im.dynamic_geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(im.dynamic_geometry);
  rtcCommitScene(im.dynamic_scene);
  im.check("updating the dynamic boxes");
}

namespace {

std::optional<double> castOne(RTCScene first, RTCScene second, const Vec3& origin, const Vec3& dir,
                              double t_max) {
  const double norm = dir.norm();
  if (!(norm > 0.0) || !(t_max >= 0.0)) return std::nullopt;
  const Vec3 d = dir / norm;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(std::min(t_max, 1e30));
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  bool hit = false;
  for (RTCScene scene : {first, second}) {
    if (!scene) continue;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &ctx, &rh);
    hit = hit || rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  if (!hit) return std::nullopt;
  return static_cast<double>(rh.ray.tfar);
}

}  // namespace

std::optional<double> RayScene::raycast(const Vec3& origin, const Vec3& dir, double t_max) const {
  return castOne(impl_->static_scene, impl_->dynamic_scene, origin, dir, t_max);
}

std::optional<double> RayScene::raycastStatic(const Vec3& origin, const Vec3& dir,
                                              double t_max) const {
  return castOne(impl_->static_scene, nullptr, origin, dir, t_max);
}

void RayScene::renderDepth(const CameraModel& camera, const Pose& pose, DepthImage* out) const {
  const Impl& im = *impl_;
  const int w = camera.width();
  const int h = camera.height();
  if (out->width != w || out->height != h ||
      out->depth_m.size() != static_cast<std::size_t>(w) * h) {
    *out = DepthImage(w, h);
  }
  out->body_pose = pose;
  const Isometry3 T = camera.cameraToWorld(pose);
  const Vec3 o = T.translation();
  const Mat3 R = T.linear();
  const double range = camera.range_m();

  // Camera-frame ray (1, ry[u], rz[v]): depth along the axis is the ray parameter itself.
  std::vector<float> ry(static_cast<std::size_t>(w));
  std::vector<float> rz(static_cast<std::size_t>(h));
  for (int u = 0; u < w; ++u) ry[u] = static_cast<float>(camera.pixelRay(u, 0).y());
  for (int v = 0; v < h; ++v) rz[v] = static_cast<float>(camera.pixelRay(0, v).z());
  const Eigen::Vector3f ax = R.col(0).cast<float>();
  const Eigen::Vector3f ay = R.col(1).cast<float>();
  const Eigen::Vector3f az = R.col(2).cast<float>();
  const Eigen::Vector3f of = o.cast<float>();
  const auto frange = static_cast<float>(range);

  // Screen-space rectangles [u0, u1] x [v0, v1] of the dynamic boxes within range.
  struct Rect {
    int u0, v0, u1, v1;
  };
  std::vector<Rect> rects;
  if (im.dynamic_scene) {
    const Isometry3 T_cam_world = T.inverse();
    for (const Aabb& b : im.live_boxes) {
      if (b.distance(o) > range) continue;
      int behind = 0;
      double umin = kInf, vmin = kInf, umax = -kInf, vmax = -kInf;
      for (int i = 0; i < 8; ++i) {
        const Vec3 pc = T_cam_world * boxCorner(b, i);
        if (pc.x() <= 1e-6) {
          ++behind;
          continue;
        }
        const auto uv = camera.project(pc);
        umin = std::min(umin, uv->x());
        umax = std::max(umax, uv->x());
        vmin = std::min(vmin, uv->y());
        vmax = std::max(vmax, uv->y());
      }
      if (behind == 8) continue;
      if (behind > 0) {
        rects.push_back({0, 0, w - 1, h - 1});  // straddles the camera plane: be conservative
        continue;
      }
      // Pixel u spans [u - 0.5, u + 0.5] in projected coordinates; keep a pixel of margin.
      const auto clampi = [](double x, int lo, int hi) {
        return static_cast<int>(std::clamp(x, static_cast<double>(lo), static_cast<double>(hi)));
      };
      Rect r{clampi(std::floor(umin - 0.5) - 1, 0, w - 1),
             clampi(std::floor(vmin - 0.5) - 1, 0, h - 1),
             clampi(std::ceil(umax + 0.5) + 1, 0, w - 1),
             clampi(std::ceil(vmax + 0.5) + 1, 0, h - 1)};
      if (umax + 1.5 < 0.0 || vmax + 1.5 < 0.0 || umin - 1.5 > w - 1 || vmin - 1.5 > h - 1) {
        continue;  // entirely off screen
      }
      rects.push_back(r);
    }
  }

  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  // Fields Embree only reads are filled once; per tile only directions, tfar and geomID change.
  for (int j = 0; j < 16; ++j) {
    rh.ray.org_x[j] = of.x();
    rh.ray.org_y[j] = of.y();
    rh.ray.org_z[j] = of.z();
    rh.ray.tnear[j] = 0.0f;
    rh.ray.time[j] = 0.0f;
    rh.ray.mask[j] = 0xFFFFFFFFu;
    rh.ray.id[j] = static_cast<unsigned>(j);
    rh.ray.flags[j] = 0;
  }
  // Per band of kTile rows: the axial tfar of every pixel (range / |(1, ry, rz)|), vectorised.
  const Eigen::ArrayXf ry2 = Eigen::Map<const Eigen::ArrayXf>(ry.data(), w).square();
  Eigen::ArrayXXf band_tfar(w, kTile);
  float* depth = out->depth_m.data();
  for (int v0 = 0; v0 < h; v0 += kTile) {
    const int rows = std::min(kTile, h - v0);
    for (int r = 0; r < rows; ++r) {
      band_tfar.col(r) = frange / (ry2 + (1.0f + rz[v0 + r] * rz[v0 + r])).sqrt();
    }
    for (int u0 = 0; u0 < w; u0 += kTile) {
      const int cols = std::min(kTile, w - u0);
      for (int r = 0; r < kTile; ++r) {
        const float cz = rz[std::min(v0 + r, h - 1)];
        const Eigen::Vector3f base = ax + cz * az;
        const float* tf = &band_tfar(u0, std::min(r, rows - 1));
        for (int c = 0; c < kTile; ++c) {
          const int j = kTile * r + c;
          const int cc = std::min(c, cols - 1);  // padding lanes repeat a valid ray, masked off
          const float cy = ry[u0 + cc];
          rh.ray.dir_x[j] = base.x() + cy * ay.x();
          rh.ray.dir_y[j] = base.y() + cy * ay.y();
          rh.ray.dir_z[j] = base.z() + cy * ay.z();
          rh.ray.tfar[j] = tf[cc];
          rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
          valid[j] = (c < cols && r < rows) ? -1 : 0;
        }
      }
      rtcIntersect16(valid, im.static_scene, &ctx, &rh);
      bool dyn = false;
      for (const Rect& rc : rects) {
        if (rc.u0 <= u0 + kTile - 1 && u0 <= rc.u1 && rc.v0 <= v0 + kTile - 1 && v0 <= rc.v1) {
          dyn = true;
          break;
        }
      }
      // A hit in the dynamic scene shortens tfar and sets geomID; static hits stay otherwise.
      if (dyn) rtcIntersect16(valid, im.dynamic_scene, &ctx, &rh);
      for (int r = 0; r < rows; ++r) {
        float* row = depth + static_cast<std::size_t>(v0 + r) * w + u0;
        for (int c = 0; c < cols; ++c) {
          const int j = kTile * r + c;
          row[c] =
              rh.hit.geomID[j] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[j] : DepthImage::kNoReturn;
        }
      }
    }
  }
}

namespace {

float roundUp(double x) {
  const auto f = static_cast<float>(std::min(x, 1e30));
  return std::nextafter(f, std::numeric_limits<float>::infinity());
}

}  // namespace

double RayScene::distanceToStatic(const Vec3& p, double max_distance_m) const {
  const Impl& im = *impl_;
  if (im.mesh.empty() || !(max_distance_m > 0.0)) return std::max(max_distance_m, 0.0);
  struct Ctx {
    const Impl* impl;
    Vec3 p;
    double best;
  } ctx{&im, p, max_distance_m};
  RTCPointQuery q;
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  q.time = 0.0f;
  q.radius = roundUp(max_distance_m);
  RTCPointQueryContext qctx;
  rtcInitPointQueryContext(&qctx);
  rtcPointQuery(
      im.static_scene, &q, &qctx,
      [](RTCPointQueryFunctionArguments* args) -> bool {
        auto* c = static_cast<Ctx*>(args->userPtr);
        const Triangle t = c->impl->triangle(args->primID);
        const double d = (closestPointOnTriangle(c->p, t.a, t.b, t.c) - c->p).norm();
        if (d < c->best) {
          c->best = d;
          args->query->radius = roundUp(d);
          return true;
        }
        return false;
      },
      &ctx);
  return std::min(ctx.best, max_distance_m);
}

double RayScene::distanceToStatic(const Aabb& box, double max_distance_m) const {
  const Impl& im = *impl_;
  if (im.mesh.empty() || box.empty() || !(max_distance_m > 0.0)) {
    return std::max(max_distance_m, 0.0);
  }
  // A triangle at distance d from the centre is at least d - half_diag from the box, so the
  // query radius best + half_diag never misses the closest one.
  struct Ctx {
    const Impl* impl;
    Aabb box;
    Vec3 centre;
    double half_diag;
    double best;
  } ctx{&im, box, box.center(), 0.5 * (box.max - box.min).norm(), max_distance_m};
  RTCPointQuery q;
  q.x = static_cast<float>(ctx.centre.x());
  q.y = static_cast<float>(ctx.centre.y());
  q.z = static_cast<float>(ctx.centre.z());
  q.time = 0.0f;
  q.radius = roundUp((max_distance_m + ctx.half_diag) * (1.0 + 1e-6));
  RTCPointQueryContext qctx;
  rtcInitPointQueryContext(&qctx);
  rtcPointQuery(
      im.static_scene, &q, &qctx,
      [](RTCPointQueryFunctionArguments* args) -> bool {
        auto* c = static_cast<Ctx*>(args->userPtr);
        if (c->best <= 0.0) return false;
        const Triangle t = c->impl->triangle(args->primID);
        const double dc = (closestPointOnTriangle(c->centre, t.a, t.b, t.c) - c->centre).norm();
        if (dc - c->half_diag >= c->best) return false;
        const double d = boxTriangleDistance(t.a, t.b, t.c, c->box);
        if (d < c->best) {
          c->best = d;
          args->query->radius = roundUp((d + c->half_diag) * (1.0 + 1e-6));
          return true;
        }
        return false;
      },
      &ctx);
  return std::min(ctx.best, max_distance_m);
}

std::vector<std::uint32_t> RayScene::staticTrianglesNear(const Aabb& box) const {
  const Impl& im = *impl_;
  std::vector<std::uint32_t> out;
  if (im.mesh.empty() || box.empty()) return out;
  struct Ctx {
    const Impl* impl;
    Aabb box;
    std::vector<std::uint32_t>* out;
  } ctx{&im, box, &out};
  const Vec3 c = box.center();
  RTCPointQuery q;
  q.x = static_cast<float>(c.x());
  q.y = static_cast<float>(c.y());
  q.z = static_cast<float>(c.z());
  q.time = 0.0f;
  // The sphere around the box (plus float slack) contains every overlapping triangle's box.
  const double half_diag = 0.5 * (box.max - box.min).norm();
  q.radius = roundUp(half_diag * (1.0 + 1e-6) + 1e-6 * (1.0 + c.cwiseAbs().maxCoeff()));
  RTCPointQueryContext qctx;
  rtcInitPointQueryContext(&qctx);
  rtcPointQuery(
      im.static_scene, &q, &qctx,
      [](RTCPointQueryFunctionArguments* args) -> bool {
        auto* cx = static_cast<Ctx*>(args->userPtr);
        const Triangle t = cx->impl->triangle(args->primID);
        Aabb tb;
        tb.extend(t.a);
        tb.extend(t.b);
        tb.extend(t.c);
        if (tb.intersects(cx->box)) cx->out->push_back(args->primID);
        return false;
      },
      &ctx);
  // High-quality BVHs use spatial splits, so a triangle can be reported more than once.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool RayScene::staticIntersects(const Aabb& box) const {
  for (const std::uint32_t i : staticTrianglesNear(box)) {
    const Triangle t = impl_->triangle(i);
    if (triangleIntersectsBox(t.a, t.b, t.c, box)) return true;
  }
  return false;
}

}  // namespace dep
