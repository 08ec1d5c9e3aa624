// Off-screen OpenGL 1.x through OSMesa (Mesa's llvmpipe, no display), then a cairo overlay for the
// text. Anti-aliasing: the scene is drawn at kSupersample x the size and box-filtered down.
#include "render/internal/osmesa_renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "render/internal/canvas.h"
#include "render/plot.h"

namespace thrustspace::render::internal {
namespace {

constexpr int kSupersample = 2;
constexpr double kMargin = 1.3;          // half frame over the half extent of the projected box
constexpr double kMinAxisPixels = 40.0;  // an axis shorter on screen is seen end on: not drawn
constexpr double kTickCharPixels = 7.5;  // width of a tick label's character (DejaVu Sans 12 px)
constexpr double kTitleBand = 48.0;      // pixels above the scene for the title

// OSMesa contexts are not shared between threads here; one render at a time keeps it simple.
std::mutex& RenderLock() {
  static std::mutex lock;
  return lock;
}

struct Camera {
  Eigen::Matrix4d view;        // world -> eye
  Eigen::Matrix4d projection;  // eye -> clip (orthographic)
  int width = 0, height = 0;   // output pixels

  Eigen::Vector2d Pixel(const Eigen::Vector3d& p) const {
    const Eigen::Vector4d clip = projection * view * p.homogeneous();
    return {(clip.x() / clip.w() + 1.0) * 0.5 * width, (1.0 - clip.y() / clip.w()) * 0.5 * height};
  }
  double Depth(const Eigen::Vector3d& p) const { return (view * p.homogeneous()).z(); }
  Eigen::Vector3d Forward() const { return -view.block<1, 3>(2, 0).transpose(); }
};

Eigen::AlignedBox3d Bounds(const Scene3d& scene) {
  if (scene.bounds && !scene.bounds->isEmpty()) return *scene.bounds;
  Eigen::AlignedBox3d box;
  for (const Mesh3d& m : scene.meshes) {
    for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) box.extend(m.vertices.row(i).transpose());
  }
  for (const Lines3d& l : scene.lines) {
    for (const Eigen::Vector3d& p : l.points) box.extend(p);
  }
  for (const Label3d& l : scene.labels) box.extend(l.position);
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  return box;
}

// The frame of the scene starts `top` pixels below the canvas's top edge (below the title and the
// legend), so that neither ever covers the data.
Camera MakeCamera(const Eigen::AlignedBox3d& box, const View3d& view, int width, int height,
                  double top) {
  const double az = view.azimuth_deg * M_PI / 180.0, el = view.elevation_deg * M_PI / 180.0;
  const Eigen::Vector3d eye(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d up =
      std::abs(std::sin(el)) > 0.999 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(0.5 * box.diagonal().norm(), 1e-12);
  const Eigen::Vector3d f = -eye;
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Camera c;
  c.width = width;
  c.height = height;
  c.view.setIdentity();
  c.view.block<1, 3>(0, 0) = s.transpose();
  c.view.block<1, 3>(1, 0) = u.transpose();
  c.view.block<1, 3>(2, 0) = -f.transpose();
  c.view.block<3, 1>(0, 3) = -c.view.block<3, 3>(0, 0) * (centre + 3.0 * radius * eye);
  // Fit the projected box corners (not the bounding sphere) with a margin for labels.
  double extent_x = 1e-12, extent_y = 1e-12;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(k & 1 ? box.max().x() : box.min().x(),
                                 k & 2 ? box.max().y() : box.min().y(),
                                 k & 4 ? box.max().z() : box.min().z());
    const Eigen::Vector3d d = corner - centre;
    extent_x = std::max(extent_x, std::abs(d.dot(s)));
    extent_y = std::max(extent_y, std::abs(d.dot(u)));
  }
  const double below = height - top;  // pixels left for the scene
  const double aspect = static_cast<double>(width) / below;
  const double half_h = kMargin * std::max(extent_y, extent_x / aspect);
  const double half_w = half_h * aspect;
  const double near = 0.5 * radius, far = 6.0 * radius;
  c.projection.setZero();
  c.projection(0, 0) = 1.0 / half_w;
  // The box's centre at the centre of the part below `top`, its height fitted to that part.
  c.projection(1, 1) = below / height / half_h;
  c.projection(1, 3) = -top / height;
  c.projection(2, 2) = -2.0 / (far - near);
  c.projection(2, 3) = -(far + near) / (far - near);
  c.projection(3, 3) = 1.0;
  return c;
}

void CheckMesh(const Mesh3d& m) {
  const Eigen::Index v = m.vertices.rows();
  if (!m.vertex_colours.empty() && static_cast<Eigen::Index>(m.vertex_colours.size()) != v) {
    throw std::invalid_argument("a mesh needs one colour per vertex or none");
  }
  if (!m.vertices.allFinite()) throw std::invalid_argument("a mesh vertex is not finite");
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (m.triangles(t, k) < 0 || m.triangles(t, k) >= v) {
        throw std::invalid_argument("a mesh triangle names a vertex out of range");
      }
    }
  }
}

Eigen::MatrixX3d VertexNormals(const Mesh3d& m) {
  Eigen::MatrixX3d n = Eigen::MatrixX3d::Zero(m.vertices.rows(), 3);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.triangles(t, 0)),
                          b = m.vertices.row(m.triangles(t, 1)),
                          c = m.vertices.row(m.triangles(t, 2));
    const Eigen::Vector3d face = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) n.row(m.triangles(t, k)) += face.transpose();
  }
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    const double length = n.row(i).norm();
    if (length > 0.0) n.row(i) /= length;
  }
  return n;
}

void Vertex(const Mesh3d& m, const Eigen::MatrixX3d& normals, int i, const Eigen::Vector3d& face) {
  const Colour& c = m.vertex_colours.empty() ? m.colour : m.vertex_colours[i];
  glColor4d(c.r, c.g, c.b, c.a);
  if (m.smooth) {
    glNormal3d(normals(i, 0), normals(i, 1), normals(i, 2));
  } else {
    glNormal3d(face.x(), face.y(), face.z());
  }
  glVertex3d(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2));
}

bool Translucent(const Mesh3d& m) {
  if (m.vertex_colours.empty()) return m.colour.a < 1.0;
  return std::any_of(m.vertex_colours.begin(), m.vertex_colours.end(),
                     [](const Colour& c) { return c.a < 1.0; });
}

struct Triangle {
  const Mesh3d* mesh;
  const Eigen::MatrixX3d* normals;
  int index;
  double depth;
};

void DrawTriangle(const Mesh3d& m, const Eigen::MatrixX3d& normals, Eigen::Index t) {
  const int a = m.triangles(t, 0), b = m.triangles(t, 1), c = m.triangles(t, 2);
  const Eigen::Vector3d pa = m.vertices.row(a), pb = m.vertices.row(b), pc = m.vertices.row(c);
  Eigen::Vector3d face = (pb - pa).cross(pc - pa);
  if (face.norm() > 0.0) face.normalize();
  Vertex(m, normals, a, face);
  Vertex(m, normals, b, face);
  Vertex(m, normals, c, face);
}

void DrawLines(const std::vector<Lines3d>& lines) {
  glDisable(GL_LIGHTING);
  for (const Lines3d& l : lines) {
    glLineWidth(static_cast<float>(l.width_px * kSupersample));
    glColor4d(l.colour.r, l.colour.g, l.colour.b, l.colour.a);
    glBegin(GL_LINES);
    for (const Eigen::Vector3d& p : l.points) glVertex3d(p.x(), p.y(), p.z());
    glEnd();
  }
}

struct AxisLabels {
  std::vector<std::pair<Eigen::Vector3d, std::string>> ticks;   // position, text
  std::vector<std::pair<Eigen::Vector3d, std::string>> titles;  // axis names
};

// Three axes on edges of the bounding box, as in a 3-D plot: x and y along the bottom edges nearest
// the viewer, z on the vertical edge furthest left on screen; 1-2-5 ticks pointing out of the box.
AxisLabels Axes(const Scene3d& scene, const Eigen::AlignedBox3d& box, const Camera& camera,
                std::vector<Lines3d>& lines) {
  AxisLabels labels;
  if (!scene.axes.show) return labels;
  const Eigen::Vector3d forward = camera.Forward();
  const Eigen::Vector3d centre = box.center();
  const double size = box.diagonal().norm();
  Lines3d axes{{}, {0.25, 0.25, 0.25, 1.0}, 1.2, ""};
  const bool from_above = forward.z() <= 0.0;  // camera above the x-y plane: the bottom is zmin
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    Eigen::Vector3d best;
    double best_score = HUGE_VAL;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector3d p = centre;
      p[i] = c & 1 ? box.max()[i] : box.min()[i];
      p[j] = c & 2 ? box.max()[j] : box.min()[j];
      double score;
      if (k == 2) {
        score = camera.Pixel(p).x();  // leftmost vertical edge
      } else {
        const double bottom = from_above ? box.min().z() : box.max().z();
        const bool on_bottom = std::abs(p.z() - bottom) <= 1e-12 * (1.0 + std::abs(bottom));
        score = (on_bottom ? 0.0 : 1e9) + (p - centre).dot(forward);  // nearest the viewer
      }
      if (score < best_score) best_score = score, best = p;
    }
    Eigen::Vector3d a = best, b = best;
    a[k] = box.min()[k];
    b[k] = box.max()[k];
    // An axis seen end on (or nearly) is a point on screen: no line, ticks or name piled there.
    const Eigen::Vector2d screen = camera.Pixel(b) - camera.Pixel(a);
    if (screen.norm() < kMinAxisPixels) continue;
    axes.points.push_back(a);
    axes.points.push_back(b);
    Eigen::Vector3d out = best - centre;
    out[k] = 0.0;
    out = out.norm() > 0.0 ? Eigen::Vector3d(out.normalized() * 0.025 * size)
                           : Eigen::Vector3d(0.025 * size * Eigen::Vector3d::Unit(i));
    const std::vector<double> ticks = nice_ticks(box.min()[k], box.max()[k], 5);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    // Every m-th tick labelled, so that neighbouring labels never overlap along the axis: a
    // label's extent along the screen direction (its width across, its height up and down).
    std::size_t longest = 1;
    for (double t : ticks)
      longest = std::max(longest, std::to_string(std::lround(t)).size() + decimals + 1);
    const Eigen::Vector2d along = screen.normalized();
    const double needed =
        std::abs(along.x()) * (kTickCharPixels * longest + 8.0) + std::abs(along.y()) * 18.0;
    const double spacing = ticks.size() > 1 ? screen.norm() / (ticks.size() - 1) : HUGE_VAL;
    const std::size_t every = std::max<std::size_t>(1, std::ceil(needed / spacing - 1e-9));
    std::size_t index = 0;
    for (double t : ticks) {
      if (index++ % every != 0) continue;
      Eigen::Vector3d p = best;
      p[k] = t;
      axes.points.push_back(p);
      axes.points.push_back(p + out);
      char text[32];
      std::snprintf(text, sizeof text, "%.*f", std::min(decimals, 6),
                    std::abs(t) < 1e-12 * step ? 0.0 : t);
      labels.ticks.emplace_back(p + 2.4 * out, text);
    }
    Eigen::Vector3d title = best + 5.0 * out;
    title[k] = 0.5 * (box.min()[k] + box.max()[k]);
    if (k == 2) {  // the vertical axis: its name above its top end
      title = best;
      title[k] = box.max()[k] + 0.07 * size;
    }
    labels.titles.emplace_back(title, scene.axes.names[k] + " [" + scene.axes.unit + "]");
  }
  lines.push_back(axes);
  return labels;
}

// The legend in rows below the title, its items side by side while they fit the width; the scene
// is framed below it (MakeCamera's `top`), so that the legend never covers the data.
struct LegendLayout {
  std::vector<Eigen::Vector2d> items;  // per item: the swatch's left edge, the row's centre
  std::vector<std::string> texts;      // per item: its text (shortened with "..." if too wide)
  double size = kTickSize;             // font size: smaller when an entry is wider than the canvas
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  // its box; empty without a legend
  double scene_top = kTitleBand;
};

LegendLayout PlaceLegend(cairo_t* cr, const Scene3d& scene, int width, int height) {
  LegendLayout out;
  if (scene.legend.empty()) return out;
  const double row = 20.0, left = 14.0;
  // The widest entry fits the canvas: a smaller font (down to 8 px), then an ellipsis.
  const double room = width - 2.0 * left - 8.0 - 28.0 - 10.0;
  double widest = 0.0;
  for (const LegendItem& item : scene.legend) {
    widest = std::max(widest, TextWidth(cr, item.text, kTickSize));
  }
  out.size = widest > room ? std::max(8.0, kTickSize * room / widest) : kTickSize;
  for (const LegendItem& item : scene.legend) {
    std::string text = item.text;
    if (TextWidth(cr, text, out.size) > room) {
      while (text.size() > 1 && TextWidth(cr, text + "...", out.size) > room) {
        text.pop_back();
        while (!text.empty() && (static_cast<unsigned char>(text.back()) & 0xC0) == 0x80) {
          text.pop_back();  // a whole UTF-8 character
        }
      }
      text += "...";
    }
    out.texts.push_back(text);
  }
  out.x0 = left;
  out.y0 = kTitleBand;
  double x = left + 8.0, y = out.y0 + 4.0, right = x;
  for (const std::string& text : out.texts) {
    const double w = 28.0 + TextWidth(cr, text, out.size) + 18.0;
    if (x > left + 8.0 && x + w > width - left) {
      x = left + 8.0;
      y += row;
    }
    out.items.emplace_back(x, y + row / 2.0);
    x += w;
    right = std::max(right, x - 10.0);
  }
  out.x1 = std::min(right, width - 4.0);
  out.y1 = y + row + 4.0;
  // On a tiny canvas the scene keeps at least half of it (the legend may then cover its top).
  out.scene_top = std::min(out.y1 + 6.0, 0.5 * height);
  return out;
}

class OsMesaRenderer final : public Renderer3d {
 public:
  const char* name() const override { return "osmesa"; }

  std::string png(const Scene3d& scene, const View3d& view, int width, int height) const override {
    if (width < 16 || height < 16 || width > 8192 || height > 8192) {
      throw std::invalid_argument("a figure size within 16 x 16 and 8192 x 8192 pixels");
    }
    for (const Mesh3d& m : scene.meshes) CheckMesh(m);
    const Eigen::AlignedBox3d box = Bounds(scene);
    Canvas canvas(width, height);
    const LegendLayout legend = PlaceLegend(*canvas, scene, width, height);
    const Camera camera = MakeCamera(box, view, width, height, legend.scene_top);
    std::vector<Lines3d> lines = scene.lines;
    const AxisLabels axis_labels = Axes(scene, box, camera, lines);

    const int w = width * kSupersample, h = height * kSupersample;
    std::vector<uint8_t> pixels(static_cast<std::size_t>(w) * h * 4);
    {
      std::lock_guard<std::mutex> guard(RenderLock());
      OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
      if (!context) throw std::runtime_error("OSMesa could not create a context");
      const struct Release {
        OSMesaContext c;
        ~Release() { OSMesaDestroyContext(c); }
      } release{context};
      if (!OSMesaMakeCurrent(context, pixels.data(), GL_UNSIGNED_BYTE, w, h)) {
        throw std::runtime_error("OSMesa could not bind a " + std::to_string(w) + " x " +
                                 std::to_string(h) + " buffer");
      }
      Draw(scene, camera, lines, w, h);
      glFinish();
    }

    // Box filter down to the output size, into a cairo RGB24 surface (rows bottom-up in GL).
    cairo_surface_t* surface = canvas.surface.get();
    cairo_surface_flush(surface);
    unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    for (int y = 0; y < height; ++y) {
      uint32_t* row = reinterpret_cast<uint32_t*>(data + static_cast<std::size_t>(y) * stride);
      for (int x = 0; x < width; ++x) {
        int sum[3] = {0, 0, 0};
        for (int dy = 0; dy < kSupersample; ++dy) {
          const int gy = h - 1 - (y * kSupersample + dy);
          for (int dx = 0; dx < kSupersample; ++dx) {
            const uint8_t* p =
                &pixels[(static_cast<std::size_t>(gy) * w + x * kSupersample + dx) * 4];
            for (int c = 0; c < 3; ++c) sum[c] += p[c];
          }
        }
        const int n = kSupersample * kSupersample;
        const uint32_t r = (sum[0] + n / 2) / n, g = (sum[1] + n / 2) / n, b = (sum[2] + n / 2) / n;
        row[x] = 0xff000000u | (r << 16) | (g << 8) | b;
      }
    }
    cairo_surface_mark_dirty(surface);
    Overlay(*canvas, scene, camera, axis_labels, legend, width, height);
    return Png(canvas);
  }

 private:
  static void Draw(const Scene3d& scene, const Camera& camera, const std::vector<Lines3d>& lines,
                   int w, int h) {
    glViewport(0, 0, w, h);
    glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(camera.projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    const float light_position[] = {-0.35f, 0.55f, 1.0f, 0.0f};  // eye space: upper left, front
    const float ambient[] = {0.38f, 0.38f, 0.38f, 1.0f};
    const float diffuse[] = {0.68f, 0.68f, 0.68f, 1.0f};
    const float specular[] = {0.15f, 0.15f, 0.15f, 1.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, light_position);
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
    glLoadMatrixd(camera.view.data());
    glEnable(GL_LIGHT0);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_NORMALIZE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_LINE_SMOOTH);

    std::vector<Eigen::MatrixX3d> normals;
    normals.reserve(scene.meshes.size());
    for (const Mesh3d& m : scene.meshes)
      normals.push_back(m.smooth ? VertexNormals(m) : Eigen::MatrixX3d());

    // Opaque meshes, pushed back a little so that edges drawn on them stay visible.
    glEnable(GL_LIGHTING);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glBegin(GL_TRIANGLES);
    for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
      if (Translucent(scene.meshes[k])) continue;
      for (Eigen::Index t = 0; t < scene.meshes[k].triangles.rows(); ++t) {
        DrawTriangle(scene.meshes[k], normals[k], t);
      }
    }
    glEnd();

    // Translucent triangles of every mesh, back to front, without depth writes.
    std::vector<Triangle> sorted;
    for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
      const Mesh3d& m = scene.meshes[k];
      if (!Translucent(m)) continue;
      for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
        const Eigen::Vector3d centroid =
            (m.vertices.row(m.triangles(t, 0)) + m.vertices.row(m.triangles(t, 1)) +
             m.vertices.row(m.triangles(t, 2)))
                .transpose() /
            3.0;
        sorted.push_back({&m, &normals[k], static_cast<int>(t), camera.Depth(centroid)});
      }
    }
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Triangle& a, const Triangle& b) { return a.depth < b.depth; });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBegin(GL_TRIANGLES);
    for (const Triangle& t : sorted) DrawTriangle(*t.mesh, *t.normals, t.index);
    glEnd();
    glDepthMask(GL_TRUE);
    glDisable(GL_POLYGON_OFFSET_FILL);

    DrawLines(lines);
  }

  // Every axis text kept whole inside the canvas (a label at the edge moves in, never off).
  static void Overlay(cairo_t* cr, const Scene3d& scene, const Camera& camera,
                      const AxisLabels& axes, const LegendLayout& legend, int width, int height) {
    // Below the title and the legend, inside the canvas.
    const double top = scene.legend.empty() ? kTitleBand : legend.y1;
    const auto inside = [&](const Eigen::Vector2d& px, double half_width, double half_height) {
      return Eigen::Vector2d(std::clamp(px.x(), half_width, width - half_width),
                             std::clamp(px.y(), std::min(top + half_height, height - half_height),
                                        height - half_height));
    };
    // No text over another: the thruster labels first (data), then the axis names, then the tick
    // labels, each skipped when its box meets one already placed (ticks of axes meeting at a
    // corner, an end-on axis, a name on a tick).
    std::vector<Eigen::AlignedBox2d> placed;
    const auto free_at = [&](const Eigen::Vector2d& centre, double half_width, double half_height) {
      const Eigen::AlignedBox2d box(centre - Eigen::Vector2d(half_width, half_height),
                                    centre + Eigen::Vector2d(half_width, half_height));
      for (const Eigen::AlignedBox2d& other : placed) {
        if (other.intersects(box)) return false;
      }
      placed.push_back(box);
      return true;
    };
    for (const Label3d& label : scene.labels) {
      const Eigen::Vector2d px = camera.Pixel(label.position);
      const double w = TextWidth(cr, label.text, kLabelSize) + 8.0;
      placed.emplace_back(px - Eigen::Vector2d(w / 2, 10), px + Eigen::Vector2d(w / 2, 10));
      cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
      cairo_rectangle(cr, px.x() - w / 2, px.y() - 10, w, 20);
      cairo_fill(cr);
      Text(cr, label.text, px.x(), px.y(), kLabelSize, Align::kCentre, true);
    }
    for (const auto& [p, text] : axes.titles) {
      const double half = 0.5 * TextWidth(cr, text, kLabelSize, true) + 6.0;
      const Eigen::Vector2d px = inside(camera.Pixel(p), half, 11.0);
      placed.emplace_back(px - Eigen::Vector2d(half, 9.0), px + Eigen::Vector2d(half, 9.0));
      Text(cr, text, px.x(), px.y(), kLabelSize, Align::kCentre, true);
    }
    for (const auto& [p, text] : axes.ticks) {
      const double half = 0.5 * TextWidth(cr, text, kTickSize) + 3.0;
      const Eigen::Vector2d px = inside(camera.Pixel(p), half, 9.0);
      if (free_at(px, half - 1.0, 7.0)) Text(cr, text, px.x(), px.y(), kTickSize, Align::kCentre);
    }
    Title(cr, scene.title, width, 24);
    if (scene.legend.empty()) return;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_rectangle(cr, legend.x0, legend.y0, legend.x1 - legend.x0, legend.y1 - legend.y0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    for (std::size_t k = 0; k < scene.legend.size(); ++k) {
      const LegendItem& item = scene.legend[k];
      const Eigen::Vector2d at = legend.items[k];
      cairo_set_source_rgba(cr, item.colour.r, item.colour.g, item.colour.b,
                            std::max(item.colour.a, 0.6));
      cairo_rectangle(cr, at.x(), at.y() - 6, 22, 12);
      cairo_fill(cr);
      Text(cr, legend.texts[k], at.x() + 28, at.y(), legend.size, Align::kLeft);
    }
  }
};

}  // namespace

}  // namespace thrustspace::render::internal

// The plugin's one entry point (render/internal/osmesa_renderer.h), found with dlsym.
extern "C" thrustspace::render::Renderer3d* thrustspace_make_osmesa_renderer() {
  return new thrustspace::render::internal::OsMesaRenderer();
}
