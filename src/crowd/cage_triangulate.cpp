// The only translation unit that includes CGAL (it is heavy to compile).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "crowd/cage.h"
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

std::string pt(Vec2 p) { return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")"; }

void check_polygon(const std::vector<Vec2>& b) {
  if (b.size() < 3) throw base::Error("cage: " + std::to_string(b.size()) + " boundary vertices, expected at least 3");
  for (std::size_t k = 0; k < b.size(); ++k)
    if (!std::isfinite(b[k].x) || !std::isfinite(b[k].y))
      throw base::Error("cage: boundary vertex " + std::to_string(k) + " is not finite " + pt(b[k]));
  const EdgePair x = first_self_intersection(b);
  if (!x.none()) {
    if (x.first == x.second)
      throw base::Error("cage: boundary vertices " + std::to_string(x.first) + " and " +
                        std::to_string((x.first + 1) % b.size()) + " coincide at " + pt(b[x.first]));
    throw base::Error("cage: boundary edges " + std::to_string(x.first) + " and " + std::to_string(x.second) +
                      " intersect (the polygon is not simple)");
  }
  if (!(std::abs(signed_area2(b)) > 1e-12)) throw base::Error("cage: the boundary encloses no area");
}

// Interior grid points at least spacing/2 from the boundary.
std::vector<Vec2> interior_grid(const std::vector<Vec2>& b, double spacing) {
  double x0 = b[0].x, x1 = b[0].x, y0 = b[0].y, y1 = b[0].y;
  for (const Vec2& p : b)
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  std::vector<Vec2> out;
  const int nx = static_cast<int>(std::floor((x1 - x0) / spacing));
  const int ny = static_cast<int>(std::floor((y1 - y0) / spacing));
  if (nx > 200 || ny > 200) return out;  // absurd spacing: no grid rather than a huge mesh
  const double ox = x0 + 0.5 * ((x1 - x0) - nx * spacing), oy = y0 + 0.5 * ((y1 - y0) - ny * spacing);
  for (int iy = 0; iy <= ny; ++iy)
    for (int ix = 0; ix <= nx; ++ix) {
      const Vec2 p{ox + ix * spacing, oy + iy * spacing};
      if (point_in_polygon(b, p) && distance_to_boundary(b, p) >= 0.5 * spacing) out.push_back(p);
    }
  return out;
}

}  // namespace

CageMesh triangulate_cage(const std::vector<Vec2>& boundary_in, const TriangulateOptions& options) {
  check_polygon(boundary_in);
  std::vector<Vec2> boundary = boundary_in;
  if (signed_area2(boundary) < 0) std::reverse(boundary.begin(), boundary.end());
  const int m = static_cast<int>(boundary.size());

  double spacing = options.interior_spacing;
  if (spacing == 0) {
    double perimeter = 0;
    for (int k = 0; k < m; ++k) perimeter += norm(boundary[(k + 1) % m] - boundary[k]);
    spacing = perimeter / m;
  }
  std::vector<Vec2> interior;
  if (spacing > 0 && std::isfinite(spacing)) {
    // At most about two interior vertices per boundary vertex: the solve's
    // cost grows with the mesh, and its quality no longer does.
    const std::size_t cap = static_cast<std::size_t>(std::max(2 * m, 16));
    for (int attempt = 0; attempt < 40; ++attempt, spacing *= 1.2) {
      interior = interior_grid(boundary, spacing);
      if (interior.size() <= cap) break;
    }
  }

  CageMesh mesh;
  mesh.vertices = boundary;
  mesh.vertices.insert(mesh.vertices.end(), interior.begin(), interior.end());
  mesh.boundary_count = m;

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(mesh.vertices.size());
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
    const std::size_t before = cdt.number_of_vertices();
    handles[k] = cdt.insert(K::Point_2(mesh.vertices[k].x, mesh.vertices[k].y));
    if (cdt.number_of_vertices() == before)
      throw base::Error("cage: vertex " + std::to_string(k) + " coincides with vertex " +
                        std::to_string(handles[k]->info()));
    handles[k]->info() = static_cast<int>(k);
  }
  for (int k = 0; k < m; ++k) cdt.insert_constraint(handles[k], handles[(k + 1) % m]);
  if (cdt.number_of_vertices() != mesh.vertices.size())
    throw base::Error("cage: the triangulation added vertices (the boundary touches itself)");

  std::map<std::pair<int, int>, int> edge_index;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const Vec2 c = (1.0 / 3.0) * (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]);
    if (!point_in_polygon(boundary, c)) continue;
    mesh.triangles.push_back(t);  // CGAL faces are counter-clockwise
    for (int e = 0; e < 3; ++e) {
      const int a = std::min(t[e], t[(e + 1) % 3]), b = std::max(t[e], t[(e + 1) % 3]);
      if (edge_index.emplace(std::make_pair(a, b), static_cast<int>(mesh.edges.size())).second)
        mesh.edges.push_back({a, b});
    }
  }
  // Deterministic order whatever CGAL's internal face order.
  std::sort(mesh.triangles.begin(), mesh.triangles.end(), [](const auto& a, const auto& b) {
    auto ra = a, rb = b;
    std::rotate(ra.begin(), std::min_element(ra.begin(), ra.end()), ra.end());
    std::rotate(rb.begin(), std::min_element(rb.begin(), rb.end()), rb.end());
    return ra < rb;
  });
  for (auto& t : mesh.triangles) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(mesh.edges.begin(), mesh.edges.end());
  if (mesh.triangles.empty()) throw base::Error("cage: the triangulation has no triangle inside the boundary");
  return mesh;
}

std::vector<double> edge_ratios(const CageMesh& mesh, const std::vector<Vec2>& deformed) {
  std::vector<double> r(mesh.edges.size());
  for (std::size_t e = 0; e < mesh.edges.size(); ++e) {
    const auto [i, j] = mesh.edges[e];
    r[e] = norm(deformed[j] - deformed[i]) / norm(mesh.vertices[j] - mesh.vertices[i]);
  }
  return r;
}

}  // namespace troupe::crowd
