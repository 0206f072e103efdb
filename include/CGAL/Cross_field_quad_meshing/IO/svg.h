// Copyright (c) 2026  Cross_field_quad_meshing authors.
// All rights reserved.
//
// This file is part of the Cross_field_quad_meshing package, an extension of CGAL (www.cgal.org).
//
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Author(s)     : Cross_field_quad_meshing team

#ifndef CGAL_CROSS_FIELD_QUAD_MESHING_IO_SVG_H
#define CGAL_CROSS_FIELD_QUAD_MESHING_IO_SVG_H

#include <CGAL/Cross_field_quad_meshing/IO/atomic_file.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cross_field_quad_meshing {
namespace IO {

/*!
 * \ingroup PkgCrossFieldQuadMeshingIO
 * \brief an SVG picture of planar results, built layer by layer and written with `save()`.
 *
 * Coordinates are the (x, y) of the input (z is ignored). The picture is scaled so that the longer side of
 * the drawing's bounding box is 1000 pixels, with a margin, and +y points up. Line widths and marker sizes
 * are fixed in pixels, so they are the same fraction of the picture for every domain. A legend box on
 * the right lists the layers that were drawn. Layers are drawn in a fixed order whatever the order of the
 * calls: filled polygons, triangulation edges, crosses, polylines, boundary, then point markers.
 *
 * The output is deterministic: numbers are written with `%.6g` in pixel units.
 */
class Svg_picture
{
public:
  /// \name Layers
  /// @{

  /// draws the edges of `tm` as thin light-grey lines (layer "triangulation")
  template <class TriangleMesh>
  void add_triangulation(const TriangleMesh& tm, const std::string& colour = "#bdbdbd")
  {
    const auto vpm = get(CGAL::vertex_point, tm);
    const std::size_t l = layer("triangulation", colour, Kind::LINES, 0.6, RANK_EDGES);
    for(auto e : edges(tm))
    {
      const auto h = halfedge(e, tm);
      const auto& p = get(vpm, source(h, tm));
      const auto& q = get(vpm, target(h, tm));
      add_path(l, {to_double(p.x()), to_double(p.y()), to_double(q.x()), to_double(q.y())}, false);
    }
  }

  /// draws each boundary loop of `tm` as a closed black line (layer "boundary")
  template <class TriangleMesh>
  void add_boundary(const TriangleMesh& tm, const std::string& colour = "#000000")
  {
    typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;
    const auto vpm = get(CGAL::vertex_point, tm);
    const std::size_t l = layer("boundary", colour, Kind::LINES, 2.2, RANK_BOUNDARY);
    auto visited = get(CGAL::dynamic_halfedge_property_t<bool>(), tm);
    for(halfedge_descriptor h : halfedges(tm)) put(visited, h, false);
    for(halfedge_descriptor h0 : halfedges(tm))
    {
      if(!is_border(h0, tm) || get(visited, h0)) continue;
      std::vector<double> xy;
      for(halfedge_descriptor h = h0; !get(visited, h); h = next(h, tm))
      {
        put(visited, h, true);
        const auto& p = get(vpm, source(h, tm));
        xy.push_back(to_double(p.x()));
        xy.push_back(to_double(p.y()));
      }
      add_path(l, xy, true);
    }
  }

  /// draws corners as square markers coloured by ideal valence and labelled with their angle.
  /// `CornerRange` holds objects with `position` (with `x()`, `y()`), `angle_degrees` and `ideal_valence`,
  /// such as `Domain_corner`.
  template <class CornerRange>
  void add_corners(const CornerRange& corners)
  {
    for(const auto& c : corners)
    {
      const int n = c.ideal_valence;
      const std::string name = n >= 4 ? std::string("corner, valence 4+")
                                      : "corner, valence " + std::to_string(n) + " (" + std::to_string(90 * n) + "\xC2\xB0)";
      static const char* colours[] = {"#4daf4a", "#4daf4a", "#ff7f00", "#984ea3", "#a65628"};
      const std::size_t l = layer(name, colours[std::max(0, std::min(n, 4))], Kind::SQUARES, 5.0, RANK_POINTS);
      char label[32];
      std::snprintf(label, sizeof(label), "%.0f\xC2\xB0", c.angle_degrees);
      add_dot(l, to_double(c.position.x()), to_double(c.position.y()), label);
    }
  }

  /// same as `add_corners(corners)`; `tm` is the mesh the corners belong to (kept for symmetry with the other layers)
  template <class TriangleMesh, class CornerRange>
  void add_corners(const TriangleMesh& /* tm */, const CornerRange& corners) { add_corners(corners); }

  /// draws a cross at `(x, y)`: four branches, each `length / 2` long, one of them at `angle` radians
  /// from the +x axis (layer "cross field")
  void add_cross(double x, double y, double angle, double length, const std::string& colour = "#1f78b4")
  {
    const std::size_t l = layer("cross field", colour, Kind::CROSSES, 0.9, RANK_CROSSES);
    const double r = 0.5 * length, c = std::cos(angle) * r, s = std::sin(angle) * r;
    add_path(l, {x - c, y - s, x + c, y + s}, false);
    add_path(l, {x + s, y - c, x - s, y + c}, false);
  }

  /// draws a singularity of index `index_quarters / 4` as a dot: red for +1/4, blue for -1/4, magenta (labelled
  /// with the index) otherwise
  void add_singularity(double x, double y, int index_quarters)
  {
    std::size_t l;
    if(index_quarters == 1)       l = layer("singularity +1/4", "#e41a1c", Kind::DOTS, 5.0, RANK_POINTS);
    else if(index_quarters == -1) l = layer("singularity -1/4", "#377eb8", Kind::DOTS, 5.0, RANK_POINTS);
    else                          l = layer("singularity, other index", "#e7298a", Kind::DOTS, 5.0, RANK_POINTS);
    add_dot(l, x, y, (index_quarters == 1 || index_quarters == -1) ? std::string()
                     : (index_quarters > 0 ? "+" : "") + std::to_string(index_quarters) + "/4");
  }

  /// draws an open polyline (e.g. a separatrix); `PointRange` holds points with `x()` and `y()`
  template <class PointRange>
  void add_polyline(const PointRange& points, const std::string& colour = "#33a02c",
                    const std::string& layer_name = "separatrices")
  {
    const std::size_t l = layer(layer_name, colour, Kind::LINES, 1.6, RANK_POLYLINES);
    std::vector<double> xy;
    for(const auto& p : points) { xy.push_back(to_double(p.x())); xy.push_back(to_double(p.y())); }
    add_path(l, xy, false);
  }

  /// fills a polygon (e.g. a block or a quad) with the colour of `id` in a 12-colour palette
  template <class PointRange>
  void add_polygon(const PointRange& points, int id, const std::string& layer_name = "blocks")
  {
    static const char* palette[] = {"#a6cee3", "#b2df8a", "#fb9a99", "#fdbf6f", "#cab2d6", "#ffff99",
                                    "#8dd3c7", "#bebada", "#fb8072", "#80b1d3", "#fdb462", "#b3de69"};
    const std::size_t l = layer(layer_name, "#a6cee3", Kind::FILLS, 0.5, RANK_FILLS);
    std::vector<double> xy;
    for(const auto& p : points) { xy.push_back(to_double(p.x())); xy.push_back(to_double(p.y())); }
    Shape s;
    s.layer = l;
    s.xy = xy;
    s.closed = true;
    s.fill = palette[static_cast<std::size_t>(std::abs(id % 12))];
    shapes_.push_back(s);
  }

  /// marks a point (e.g. an irregular vertex of a quad mesh) with an orange dot
  void add_marked_point(double x, double y, const std::string& layer_name = "irregular vertices",
                        const std::string& colour = "#ff7f00")
  {
    add_dot(layer(layer_name, colour, Kind::DOTS, 4.0, RANK_POINTS), x, y, std::string());
  }
  /// @}

  /// returns true if nothing was drawn
  bool empty() const { return shapes_.empty(); }

  /// writes the picture to `os`: it starts with `<svg` and ends with `</svg>` and a newline
  void write(std::ostream& os) const
  {
    // bounding box of everything drawn
    double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
    for(const Shape& s : shapes_)
      for(std::size_t i = 0; i + 1 < s.xy.size(); i += 2)
      {
        xmin = std::min(xmin, s.xy[i]);     xmax = std::max(xmax, s.xy[i]);
        ymin = std::min(ymin, s.xy[i + 1]); ymax = std::max(ymax, s.xy[i + 1]);
      }
    if(!(xmin <= xmax)) { xmin = ymin = 0; xmax = ymax = 1; }
    const double extent = std::max(xmax - xmin, ymax - ymin);
    const double scale = extent > 0 ? drawing_size / extent : 1.;
    const double width = (xmax - xmin) * scale + 2 * margin, height = (ymax - ymin) * scale + 2 * margin;
    const double legend_height = 30 + 20 * double(layers_.size());
    const double total_width = width + legend_width, total_height = std::max(height, legend_height + 2 * margin);
    auto X = [&](double x) { return margin + (x - xmin) * scale; };
    auto Y = [&](double y) { return margin + (ymax - y) * scale; };   // +y up

    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(total_width) << "\" height=\"" << num(total_height)
       << "\" viewBox=\"0 0 " << num(total_width) << " " << num(total_height) << "\">\n";
    os << "<rect x=\"0\" y=\"0\" width=\"" << num(total_width) << "\" height=\"" << num(total_height) << "\" fill=\"#ffffff\"/>\n";

    // layers by rank, then creation order
    std::vector<std::size_t> order(layers_.size());
    for(std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [this](std::size_t a, std::size_t b) { return layers_[a].rank < layers_[b].rank; });
    for(std::size_t l : order)
    {
      const Layer& L = layers_[l];
      os << "<g id=\"layer-" << l << "\" class=\"" << xml(L.name) << "\"";
      if(L.kind == Kind::DOTS || L.kind == Kind::SQUARES)
        os << " fill=\"" << L.colour << "\" stroke=\"#000000\" stroke-width=\"0.5\">\n";
      else if(L.kind == Kind::FILLS)
        os << " stroke=\"#606060\" stroke-width=\"" << num(L.width) << "\" fill-opacity=\"0.75\">\n";
      else
        os << " fill=\"none\" stroke=\"" << L.colour << "\" stroke-width=\"" << num(L.width)
           << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
      // open and closed paths of a line layer go into one path element
      std::string d;
      for(const Shape& s : shapes_)
      {
        if(s.layer != l) continue;
        if(L.kind == Kind::DOTS || L.kind == Kind::SQUARES)
        {
          if(L.kind == Kind::DOTS)
            os << "<circle cx=\"" << num(X(s.xy[0])) << "\" cy=\"" << num(Y(s.xy[1])) << "\" r=\"" << num(L.width) << "\"/>\n";
          else
            os << "<rect x=\"" << num(X(s.xy[0]) - L.width) << "\" y=\"" << num(Y(s.xy[1]) - L.width) << "\" width=\""
               << num(2 * L.width) << "\" height=\"" << num(2 * L.width) << "\"/>\n";
          if(!s.text.empty())
            os << "<text x=\"" << num(X(s.xy[0]) + L.width + 2) << "\" y=\"" << num(Y(s.xy[1]) - L.width - 2)
               << "\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#000000\" stroke=\"none\">" << xml(s.text) << "</text>\n";
        }
        else if(L.kind == Kind::FILLS)
        {
          os << "<polygon fill=\"" << s.fill << "\" points=\"";
          for(std::size_t i = 0; i + 1 < s.xy.size(); i += 2)
            os << (i ? " " : "") << num(X(s.xy[i])) << "," << num(Y(s.xy[i + 1]));
          os << "\"/>\n";
        }
        else
        {
          for(std::size_t i = 0; i + 1 < s.xy.size(); i += 2)
            d += (i ? " L" : (d.empty() ? "M" : " M")) + num(X(s.xy[i])) + " " + num(Y(s.xy[i + 1]));
          if(s.closed) d += " Z";
        }
      }
      if(!d.empty()) os << "<path d=\"" << d << "\"/>\n";
      os << "</g>\n";
    }

    // legend
    const double lx = width + 10, ly = margin;
    os << "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"12\">\n";
    os << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" width=\"" << num(legend_width - 20) << "\" height=\""
       << num(legend_height) << "\" fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
    os << "<text x=\"" << num(lx + 8) << "\" y=\"" << num(ly + 18) << "\" font-weight=\"bold\">Legend</text>\n";
    for(std::size_t i = 0; i < order.size(); ++i)
    {
      const Layer& L = layers_[order[i]];
      const double y = ly + 38 + 20 * double(i), x = lx + 8;
      if(L.kind == Kind::DOTS)
        os << "<circle cx=\"" << num(x + 10) << "\" cy=\"" << num(y - 4) << "\" r=\"5\" fill=\"" << L.colour
           << "\" stroke=\"#000000\" stroke-width=\"0.5\"/>\n";
      else if(L.kind == Kind::SQUARES)
        os << "<rect x=\"" << num(x + 5) << "\" y=\"" << num(y - 9) << "\" width=\"10\" height=\"10\" fill=\"" << L.colour
           << "\" stroke=\"#000000\" stroke-width=\"0.5\"/>\n";
      else if(L.kind == Kind::FILLS)
        os << "<rect x=\"" << num(x + 2) << "\" y=\"" << num(y - 11) << "\" width=\"16\" height=\"12\" fill=\"" << L.colour
           << "\" stroke=\"#606060\" stroke-width=\"0.5\"/>\n";
      else if(L.kind == Kind::CROSSES)
        os << "<path d=\"M" << num(x + 4) << " " << num(y - 4) << " L" << num(x + 16) << " " << num(y - 4) << " M" << num(x + 10)
           << " " << num(y - 10) << " L" << num(x + 10) << " " << num(y + 2) << "\" stroke=\"" << L.colour
           << "\" stroke-width=\"1.2\" fill=\"none\"/>\n";
      else
        os << "<path d=\"M" << num(x) << " " << num(y - 4) << " L" << num(x + 20) << " " << num(y - 4) << "\" stroke=\""
           << L.colour << "\" stroke-width=\"" << num(std::max(1.0, L.width)) << "\" fill=\"none\"/>\n";
      os << "<text x=\"" << num(x + 28) << "\" y=\"" << num(y) << "\">" << xml(L.name) << "</text>\n";
    }
    os << "</g>\n</svg>\n";
  }

  /// returns the picture as a string (see `write()`)
  std::string to_string() const
  {
    std::ostringstream os;
    write(os);
    return os.str();
  }

  /// writes the picture to `filename` through a temporary file in the same folder that is renamed at the end,
  /// so `filename` is either complete or untouched.
  /// \throws Invalid_input naming the file when it cannot be written (e.g. its folder does not exist)
  void save(const std::string& filename) const
  {
    write_file_atomically(filename, [this](std::ostream& os) { write(os); });
  }

private:
  enum class Kind { LINES, CROSSES, DOTS, SQUARES, FILLS };
  enum Rank { RANK_FILLS = 0, RANK_EDGES = 1, RANK_CROSSES = 2, RANK_POLYLINES = 3, RANK_BOUNDARY = 4, RANK_POINTS = 5 };
  static constexpr double drawing_size = 1000.;   // pixels for the longer side of the drawing
  static constexpr double margin = 20.;
  static constexpr double legend_width = 230.;

  struct Layer
  {
    std::string name, colour;
    Kind kind;
    double width;   // stroke width, or dot radius, in pixels
    int rank;
  };
  struct Shape
  {
    std::size_t layer = 0;
    std::vector<double> xy;   // x0 y0 x1 y1 ... in input coordinates
    bool closed = false;
    std::string text, fill;
  };

  std::vector<Layer> layers_;
  std::vector<Shape> shapes_;

  template <class FT>
  static double to_double(const FT& x) { return CGAL::to_double(x); }

  std::size_t layer(const std::string& name, const std::string& colour, Kind kind, double width, int rank)
  {
    for(std::size_t i = 0; i < layers_.size(); ++i)
      if(layers_[i].name == name && layers_[i].colour == colour) return i;
    layers_.push_back(Layer{name, colour, kind, width, rank});
    return layers_.size() - 1;
  }

  void add_path(std::size_t l, const std::vector<double>& xy, bool closed)
  {
    if(xy.size() < 4) return;
    Shape s;
    s.layer = l;
    s.xy = xy;
    s.closed = closed;
    shapes_.push_back(s);
  }

  void add_dot(std::size_t l, double x, double y, const std::string& text)
  {
    Shape s;
    s.layer = l;
    s.xy = {x, y};
    s.text = text;
    shapes_.push_back(s);
  }

  static std::string num(double x)
  {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", x == 0 ? 0. : x);   // no "-0"
    return buf;
  }

  static std::string xml(const std::string& s)
  {
    std::string r;
    for(char c : s)
    {
      switch(c)
      {
        case '&': r += "&amp;"; break;
        case '<': r += "&lt;"; break;
        case '>': r += "&gt;"; break;
        case '"': r += "&quot;"; break;
        default: r += c;
      }
    }
    return r;
  }
};

} // namespace IO
} // namespace Cross_field_quad_meshing
} // namespace CGAL

#endif // CGAL_CROSS_FIELD_QUAD_MESHING_IO_SVG_H
