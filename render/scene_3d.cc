// Figure 5: GL perspective views of the truck on its terrain, composited into a cairo canvas for
// the labels. Legacy fixed-function GL (llvmpipe renders it fast enough for a handful of views).
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/angles.h"
#include "core/error.h"
#include "render/figure.h"
#include "render/figures.h"
#include "render/gl_context.h"

namespace adt::render {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector3d;

Matrix4d Perspective(double fovy_rad, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(0.5 * fovy_rad);
  Matrix4d P = Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far_m + near_m) / (near_m - far_m);
  P(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  P(3, 2) = -1.0;
  return P;
}

Matrix4d LookAt(const Vector3d& eye, const Vector3d& target, const Vector3d& up) {
  const Vector3d f = (target - eye).normalized();
  const Vector3d s = f.cross(up).normalized();
  const Vector3d u = s.cross(f);
  Matrix4d V = Matrix4d::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(eye);
  V(1, 3) = -u.dot(eye);
  V(2, 3) = f.dot(eye);
  return V;
}

void GlColour(const Colour& c) { glColor4d(c.r, c.g, c.b, c.a); }

// An axis-aligned box in the current modelview frame.
void Box(double x0, double x1, double y0, double y1, double z0, double z1) {
  const double v[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                          {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {3, 0, 4, 7}};
  const double normals[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
  glBegin(GL_QUADS);
  for (int f = 0; f < 6; ++f) {
    glNormal3dv(normals[f]);
    for (int i : faces[f]) glVertex3dv(v[i]);
  }
  glEnd();
}

// A cylinder along local y (a wheel), centred at (x, y, z).
void Wheel(double x, double y, double z, double radius, double width) {
  constexpr int kSegments = 24;
  const double y0 = y - width / 2, y1 = y + width / 2;
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kSegments; ++i) {
    const double a = 2.0 * kPi * i / kSegments;
    glNormal3d(std::cos(a), 0, std::sin(a));
    glVertex3d(x + radius * std::cos(a), y0, z + radius * std::sin(a));
    glVertex3d(x + radius * std::cos(a), y1, z + radius * std::sin(a));
  }
  glEnd();
  for (double side : {y0, y1}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, side > y ? 1 : -1, 0);
    glVertex3d(x, side, z);
    for (int i = 0; i <= kSegments; ++i) {
      const double a = 2.0 * kPi * i / kSegments;
      glVertex3d(x + 0.92 * radius * std::cos(a), side, z + 0.92 * radius * std::sin(a));
    }
    glEnd();
  }
}

void LoadPose(const Eigen::Matrix3d& R_W, const Vector3d& p_W) {
  Matrix4d M = Matrix4d::Identity();
  M.block<3, 3>(0, 0) = R_W;
  M.block<3, 1>(0, 3) = p_W;
  glPushMatrix();
  glMultMatrixd(M.data());
}

using Terrain = SceneGround;

}  // namespace

// On a regular grid covering the track with a margin: the terrain model where the bench gives
// it, else inverse-distance weighting of ground points under the hinge.
SceneGround BuildSceneGround(const RunData& run, const FigureOptions& o) {
  std::vector<Vector3d> ground;
  const std::size_t stride = std::max<std::size_t>(1, run.truth.size() / 500);
  for (std::size_t k = 0; k < run.truth.size(); k += stride) {
    ground.push_back(run.truth[k].p_WC_W - Vector3d(0, 0, o.joint_height_m));
  }
  double e_lo = 1e300, e_hi = -1e300, n_lo = 1e300, n_hi = -1e300;
  for (const auto& g : ground) {
    e_lo = std::min(e_lo, g.x()), e_hi = std::max(e_hi, g.x());
    n_lo = std::min(n_lo, g.y()), n_hi = std::max(n_hi, g.y());
  }
  const double margin = 40.0;
  Terrain t;
  t.e0 = e_lo - margin;
  t.n0 = n_lo - margin;
  const double cells = o.terrain_height_m ? 200.0 : 90.0;
  t.step = std::max({o.terrain_height_m ? 0.5 : 2.0, (e_hi - e_lo + 2 * margin) / cells, (n_hi - n_lo + 2 * margin) / cells});
  t.nx = static_cast<int>(std::ceil((e_hi - e_lo + 2 * margin) / t.step)) + 1;
  t.ny = static_cast<int>(std::ceil((n_hi - n_lo + 2 * margin) / t.step)) + 1;
  t.z.resize(static_cast<std::size_t>(t.nx) * t.ny);
  for (int j = 0; j < t.ny; ++j) {
    for (int i = 0; i < t.nx; ++i) {
      const double e = t.e0 + i * t.step, n = t.n0 + j * t.step;
      if (o.terrain_height_m) {  // the terrain model itself (a crossfall is not under the hinge track)
        t.z[static_cast<std::size_t>(j) * t.nx + i] = o.terrain_height_m(e, n);
        continue;
      }
      double wsum = 0, zsum = 0;
      for (const auto& g : ground) {
        const double d2 = (g.x() - e) * (g.x() - e) + (g.y() - n) * (g.y() - n);
        const double w = 1.0 / (d2 * d2 + 1.0);
        wsum += w;
        zsum += w * g.z();
      }
      t.z[static_cast<std::size_t>(j) * t.nx + i] = zsum / wsum;
    }
  }
  return t;
}

namespace {

void DrawTerrain(const Terrain& t) {
  const Colour a = FromRgb(196, 178, 140), b = FromRgb(184, 166, 128);
  for (int j = 0; j + 1 < t.ny; ++j) {
    glBegin(GL_QUADS);
    for (int i = 0; i + 1 < t.nx; ++i) {
      // Checker of 5 x 5 cells gives the eye scale and perspective.
      const int ci = static_cast<int>(std::floor((t.e0 + i * t.step) / 10.0));
      const int cj = static_cast<int>(std::floor((t.n0 + j * t.step) / 10.0));
      GlColour(((ci + cj) & 1) ? a : b);
      const double dzdx = (t.At(i + 1, j) - t.At(i, j)) / t.step, dzdy = (t.At(i, j + 1) - t.At(i, j)) / t.step;
      const Vector3d normal = Vector3d(-dzdx, -dzdy, 1.0).normalized();
      glNormal3dv(normal.data());
      for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        glVertex3d(t.e0 + (i + di) * t.step, t.n0 + (j + dj) * t.step, t.At(i + di, j + dj));
      }
    }
    glEnd();
  }
}

void DrawRibbon(const RunData& run, double joint_height_m) {
  std::vector<Vector3d> pts;
  for (const auto& s : run.truth) {
    if (pts.empty() || (s.p_WC_W - pts.back()).head<2>().norm() > 1.0) pts.push_back(s.p_WC_W);
  }
  if (pts.size() < 2) return;
  GlColour(kSkyBlue);
  glNormal3d(0, 0, 1);
  glBegin(GL_QUAD_STRIP);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Vector3d d = (pts[std::min(k + 1, pts.size() - 1)] - pts[k > 0 ? k - 1 : 0]);
    const Vector3d left = Vector3d(-d.y(), d.x(), 0).normalized() * 0.6;
    const Vector3d c = pts[k] - Vector3d(0, 0, joint_height_m - 0.08);
    glVertex3dv((c - left).eval().data());
    glVertex3dv((c + left).eval().data());
  }
  glEnd();
}

const std::array<Colour, 4> kAntennaColours = {kVermillion, kBlue, kBluishGreen, kReddishPurple};

void DrawTruck(const RunData& run, const TruthSample& s, double joint_height_m) {
  const TruckShape& sh = run.shape;
  const double hw = 0.5 * sh.width_m, ground_z = -joint_height_m, axle_z = ground_z + sh.wheel_radius_m;
  // Front section: chassis, cab, engine hood.
  LoadPose(s.X_WF.linear(), s.p_WC_W);
  GlColour(FromRgb(70, 70, 70));
  Box(sh.gap_m, sh.front_length_m, -0.35 * hw, 0.35 * hw, axle_z - 0.2, axle_z + 0.5);
  GlColour(kYellow);
  Box(sh.front_length_m - 2.6, sh.front_length_m, -hw, hw, axle_z + 0.5, axle_z + 1.9);
  Box(sh.gap_m + 0.3, sh.front_length_m - 2.6, -hw, hw, axle_z + 0.5, axle_z + 1.0);
  GlColour(FromRgb(90, 120, 140));
  Box(sh.gap_m + 0.4, sh.front_length_m - 2.6, -0.9 * hw, 0.6 * hw, axle_z + 1.0, axle_z + 2.7);
  GlColour(FromRgb(35, 35, 35));
  for (double x : sh.front_axle_x_m) {
    for (double side : {-1.0, 1.0}) Wheel(x, side * 0.5 * sh.track_m, axle_z, sh.wheel_radius_m, sh.wheel_width_m);
  }
  glPopMatrix();
  // Rear section: chassis and dump body.
  LoadPose(s.X_WR.linear(), s.p_WC_W);
  GlColour(FromRgb(70, 70, 70));
  Box(-sh.rear_length_m, -sh.gap_m, -0.35 * hw, 0.35 * hw, axle_z - 0.2, axle_z + 0.5);
  GlColour(kOrange);
  Box(-sh.rear_length_m, -sh.gap_m - 0.3, -hw, hw, axle_z + 0.9, axle_z + 2.3);
  GlColour(FromRgb(35, 35, 35));
  for (double x : sh.rear_axle_x_m) {
    for (double side : {-1.0, 1.0}) Wheel(x, side * 0.5 * sh.track_m, axle_z, sh.wheel_radius_m, sh.wheel_width_m);
  }
  glPopMatrix();
  // Hinge: a dark post at the control point.
  LoadPose(s.X_WF.linear(), s.p_WC_W);
  GlColour(kBlack);
  Box(-0.25, 0.25, -0.25, 0.25, axle_z - 0.3, axle_z + 1.2);
  glPopMatrix();
  // Antennas: masts and coloured heads at the true phase centres.
  for (int i = 0; i < kNumAntennas; ++i) {
    const bool front = AntennaLayout::OnFront(i);
    LoadPose((front ? s.X_WF : s.X_WR).linear(), s.p_WC_W);
    const Vector3d a = run.antennas.p_JA(i);
    GlColour(FromRgb(120, 120, 120));
    Box(a.x() - 0.05, a.x() + 0.05, a.y() - 0.05, a.y() + 0.05, axle_z + 1.0, a.z());
    GlColour(kAntennaColours[i]);
    Box(a.x() - 0.22, a.x() + 0.22, a.y() - 0.22, a.y() + 0.22, a.z() - 0.08, a.z() + 0.08);
    glPopMatrix();
  }
}

Image Downsample(const Image& big, int factor) {
  if (factor == 1) return big;
  Image out(big.width / factor, big.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int r = 0, g = 0, b = 0, a = 0;
      for (int j = 0; j < factor; ++j) {
        for (int i = 0; i < factor; ++i) {
          const Rgba8& p = big.at(x * factor + i, y * factor + j);
          r += p.r, g += p.g, b += p.b, a += p.a;
        }
      }
      out.at(x, y) = Rgba8{static_cast<std::uint8_t>((r + n / 2) / n), static_cast<std::uint8_t>((g + n / 2) / n),
                           static_cast<std::uint8_t>((b + n / 2) / n), static_cast<std::uint8_t>((a + n / 2) / n)};
    }
  }
  return out;
}

}  // namespace

std::vector<std::size_t> SceneViewEpochs(const RunData& run, const FigureOptions& o) {
  std::vector<std::size_t> idx;
  auto nearest = [&](double t) {
    auto it = std::lower_bound(run.truth.begin(), run.truth.end(), t,
                               [](const TruthSample& s, double v) { return s.t_sec < v; });
    if (it == run.truth.end()) return run.truth.size() - 1;
    const std::size_t k = static_cast<std::size_t>(it - run.truth.begin());
    if (k > 0 && t - run.truth[k - 1].t_sec < it->t_sec - t) return k - 1;
    return k;
  };
  if (!o.scene_times_sec.empty()) {
    for (double t : o.scene_times_sec) idx.push_back(nearest(t));
    return idx;
  }
  std::size_t k_max = 0;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    if (run.truth[k].articulation_rad > run.truth[k_max].articulation_rad) k_max = k;
  }
  std::size_t k_min = 0;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    if (run.truth[k].articulation_rad < run.truth[k_min].articulation_rad) k_min = k;
  }
  // Start, both extreme articulations, and the middle of the run; where these coincide (a circle
  // has one articulation) quarter points fill in, so the 2 x 2 grid has no empty panel.
  const std::size_t n = run.truth.size();
  auto add = [&](std::size_t k) {
    if (idx.size() < 4 && std::find(idx.begin(), idx.end(), k) == idx.end()) idx.push_back(k);
  };
  for (std::size_t k : {std::size_t{0}, k_max, k_min, n / 2, n - 1, n / 4, (3 * n) / 4}) add(k);
  for (std::size_t k = 0; k < n && idx.size() < 4; ++k) add(k);
  std::sort(idx.begin(), idx.end());
  return idx;
}

Image RenderSceneFigure(const RunData& run, const FigureOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("figure options: " + why);
  ValidateRunData(run);
  const std::vector<std::size_t> epochs = SceneViewEpochs(run, o);
  Canvas canvas(o.width_px, o.height_px);
  canvas.set_font_px(o.font_px);
  canvas.set_draw_text(o.draw_text);
  const double f = o.font_px;
  canvas.Text("3-D view of the truck on its terrain (blue ribbon: true hinge track)" +
                  (run.name.empty() ? std::string() : "  —  " + run.name),
              0.9 * f, 0.6 * f, HAlign::kLeft, VAlign::kTop, 1.25, true);
  const int count = static_cast<int>(epochs.size());
  // One row up to three views, else two rows: never a whole empty panel below three.
  const int cols = count <= 3 ? std::max(count, 1) : (count + 1) / 2, rows_n = (count + cols - 1) / cols;
  const double top = 2.6 * f, caption_h = 2.0 * f;
  const int view_w = static_cast<int>((o.width_px - (cols + 1) * 0.5 * f) / cols);
  const int view_h = static_cast<int>((o.height_px - top) / rows_n - caption_h - 0.5 * f);
  if (view_w < 16 || view_h < 16) throw InputError("figure options: too small for " + std::to_string(count) + " views");
  const int ss = o.scene_supersample;
  std::unique_ptr<GlContext> gl = GlContext::Create(view_w * ss, view_h * ss);
  gl->MakeCurrent();
  const Terrain terrain = BuildSceneGround(run, o);
  // The static geometry goes into a display list once and is replayed per view.
  const GLuint world = glGenLists(1);
  glNewList(world, GL_COMPILE);
  DrawTerrain(terrain);
  DrawRibbon(run, o.joint_height_m);
  glEndList();

  for (int v = 0; v < count; ++v) {
    const TruthSample& s = run.truth[epochs[v]];
    const double yaw = std::atan2(s.X_WF.linear()(1, 0), s.X_WF.linear()(0, 0));
    // Behind and to the left of the front section, looking down at the hinge.
    const double azimuth = yaw + DegToRad(180.0 + 50.0), elevation = DegToRad(32.0), distance = 30.0;
    const Vector3d target = s.p_WC_W + Vector3d(0, 0, 0.5);
    const Vector3d eye = target + distance * Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                      std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const Matrix4d P = Perspective(DegToRad(42.0), static_cast<double>(view_w) / view_h, 1.0, 2000.0);
    const Matrix4d V = LookAt(eye, target, Vector3d::UnitZ());

    glViewport(0, 0, view_w * ss, view_h * ss);
    glClearColor(0.86f, 0.91f, 0.96f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_NORMALIZE);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    const GLfloat ambient[4] = {0.45f, 0.45f, 0.45f, 1.0f}, diffuse[4] = {0.65f, 0.65f, 0.65f, 1.0f};
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(P.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(V.data());
    const GLfloat sun_W[4] = {0.4f, 0.3f, 1.0f, 0.0f};  // directional, from the south-west, high
    glLightfv(GL_LIGHT0, GL_POSITION, sun_W);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glCallList(world);
    glDisable(GL_POLYGON_OFFSET_FILL);
    DrawTruck(run, s, o.joint_height_m);
    const Image view = Downsample(gl->ReadPixels(), ss);

    const int col = v % cols, row = v / cols;
    const double x0 = 0.5 * f + col * (view_w + 0.5 * f), y0 = top + row * (view_h + caption_h + 0.5 * f);
    canvas.DrawImage(view, x0, y0);
    // Antenna labels at the projected phase centres.
    for (int i = 0; i < kNumAntennas; ++i) {
      const Eigen::Vector4d c = P * V * s.p_WA_W[i].homogeneous();
      if (c.w() <= 0) continue;
      const double px = x0 + 0.5 * (c.x() / c.w() + 1.0) * view_w, py = y0 + 0.5 * (1.0 - c.y() / c.w()) * view_h;
      std::string label(1, 'A');
      label += static_cast<char>('1' + i);
      canvas.Text(label, px + 6, py - 6, HAlign::kLeft, VAlign::kBottom, 0.9, true,
                  kAntennaColours[i]);
    }
    char caption[160];
    std::snprintf(caption, sizeof(caption), "t = %.1f s   heading %.1f°   articulation %.1f°   speed %.1f m/s",
                  s.t_sec, RadToDeg(s.heading_rad), RadToDeg(s.articulation_rad), s.speed_mps);
    canvas.Text(caption, x0 + 0.3 * f, y0 + view_h + 0.4 * f, HAlign::kLeft, VAlign::kTop, 0.95);
  }
  glDeleteLists(world, 1);
  return canvas.ToImage();
}

}  // namespace adt::render
