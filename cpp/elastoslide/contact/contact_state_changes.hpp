#pragma once
/// @file contact_state_changes.hpp
/// Which contact points change state (open, stick, slip: rough_plane.hpp) from one of
/// Newton's evaluations to the next within a step, so that a step that fails can say which
/// points cycle and between which states (points flipping back and forth are what keeps a
/// contact Newton from converging; CONTACT.md).

#include <algorithm>
#include <string>
#include <vector>

#include "elastoslide/contact/rough_plane.hpp"

namespace elastoslide {

class ContactStateChanges {
public:
  /// Forgets the last step's record: `points` contact points, none seen yet.
  void start(std::size_t points) { points_.assign(points, Point{}); }

  /// Contact point c's state at this evaluation.
  void record(std::size_t c, ContactState state) {
    if (c >= points_.size()) return;  // outside a step (initialize, restore)
    Point& p = points_[c];
    const int s = static_cast<int>(state);
    if (p.state >= 0 && s != p.state) {
      ++p.changes;
      p.from = p.state;
      p.to = s;
    }
    p.state = s;
  }

  /// The points that changed state more than `at_least` − 1 times, most changes first (at
  /// most five named, by contact point and node), e.g. "3 contact points changed state 4 or
  /// more times within Newton: point 12 (node 40) 7 times, last stick -> slip; ...";
  /// empty if none did.
  std::string summary(const std::vector<Index>& nodes, int at_least = 4) const {
    std::vector<std::size_t> cycling;
    for (std::size_t c = 0; c < points_.size(); ++c)
      if (points_[c].changes >= at_least) cycling.push_back(c);
    if (cycling.empty()) return "";
    std::stable_sort(cycling.begin(), cycling.end(),
                     [&](std::size_t a, std::size_t b) { return points_[a].changes > points_[b].changes; });
    static const char* names[] = {"open", "stick", "slip"};
    std::string out = std::to_string(cycling.size()) + " contact point" + (cycling.size() > 1 ? "s" : "") +
                      " changed state " + std::to_string(at_least) + " or more times within Newton: ";
    for (std::size_t k = 0; k < std::min<std::size_t>(cycling.size(), 5); ++k) {
      const std::size_t c = cycling[k];
      const Point& p = points_[c];
      out += (k ? "; point " : "point ") + std::to_string(c) + " (node " + std::to_string(nodes[c]) + ") " +
             std::to_string(p.changes) + " times, last " + names[p.from] + " -> " + names[p.to];
    }
    return cycling.size() > 5 ? out + "; ..." : out;
  }

private:
  struct Point {
    int state = -1, changes = 0, from = 0, to = 0;
  };
  std::vector<Point> points_;
};

}  // namespace elastoslide
