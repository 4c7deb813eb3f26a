#include "simplify/link_condition.h"

#include <algorithm>
#include <array>

namespace ptet {

namespace {

// The corners of tet t other than v, as a face of Lk(v).
std::array<VertexId, 3> face_without(const Tet& t, VertexId v) {
    std::array<VertexId, 3> f{};
    int k = 0;
    for (VertexId x : t) {
        if (x != v && k < 3) f[k++] = x;
    }
    return f;
}

bool holds_both(const std::array<VertexId, 3>& f, VertexId x, VertexId y) {
    const bool hx = f[0] == x || f[1] == x || f[2] == x;
    const bool hy = f[0] == y || f[1] == y || f[2] == y;
    return hx && hy;
}

bool same_set(std::array<VertexId, 3> f, std::array<VertexId, 3> g) {
    std::sort(f.begin(), f.end());
    std::sort(g.begin(), g.end());
    return f == g;
}

bool has_corner(const Triangle& t, VertexId x) { return t[0] == x || t[1] == x || t[2] == x; }

// How many of the triangles `list` names have corner x.
int holding(const WorkingMesh& mesh, const std::vector<TriangleId>& list, VertexId x) {
    int n = 0;
    for (TriangleId t : list) n += has_corner(mesh.triangles[t], x);
    return n;
}

// The corners of boundary triangle t other than v and w (one, or two when t holds only v).
int others(const Triangle& t, VertexId v, VertexId w, VertexId out[2]) {
    int k = 0;
    for (VertexId x : t) {
        if (x != v && x != w && k < 2) out[k++] = x;
    }
    return k;
}

}  // namespace

bool LinkCondition::holds(const WorkingMesh& mesh, const EdgeNeighbourhood& e) {
    if (!mesh.has_regions()) return holds_in(mesh, e);
    // Around an edge inside one region, with no interface at either end, the region is the
    // domain there: one test. Otherwise the domain's, then each region's around the edge.
    regions_.clear();
    for (const auto* tets : {&e.shared, &e.only_a, &e.only_b})
        for (TetId t : *tets)
            if (std::find(regions_.begin(), regions_.end(), mesh.tet_region[t]) == regions_.end()) regions_.push_back(mesh.tet_region[t]);
    bool interface = false;
    for (const auto* triangles : {&e.triangles_shared, &e.triangles_only_a, &e.triangles_only_b})
        for (TriangleId t : *triangles) interface = interface || mesh.triangle_sides[t].interface;
    if (regions_.size() == 1 && !interface) return holds_in(mesh, e);
    if (!holds_in_baffles(mesh, e)) return false;
    restrict_to(mesh, e, nullptr);
    if (!holds_in(mesh, part_)) return false;
    std::sort(regions_.begin(), regions_.end());
    for (const std::int32_t r : regions_) {
        restrict_to(mesh, e, &r);
        if (!holds_in(mesh, part_)) return false;
    }
    return true;
}

void LinkCondition::restrict_to(const WorkingMesh& mesh, const EdgeNeighbourhood& e, const std::int32_t* region) {
    part_.a = e.a;
    part_.b = e.b;
    const auto tets = [&](const std::vector<TetId>& from, std::vector<TetId>& to) {
        to.clear();
        for (TetId t : from)
            if (!region || mesh.tet_region[t] == *region) to.push_back(t);
    };
    tets(e.shared, part_.shared);
    tets(e.only_a, part_.only_a);
    tets(e.only_b, part_.only_b);
    const auto triangles = [&](const std::vector<TriangleId>& from, std::vector<TriangleId>& to) {
        to.clear();
        for (TriangleId t : from) {
            const auto& s = mesh.triangle_sides[t];
            if (region ? !s.baffle() && (s.inside == *region || (s.interface && s.across == *region)) : !s.interface) to.push_back(t);
        }
    };
    triangles(e.triangles_shared, part_.triangles_shared);
    triangles(e.triangles_only_a, part_.triangles_only_a);
    triangles(e.triangles_only_b, part_.triangles_only_b);
}

bool LinkCondition::holds_in_baffles(const WorkingMesh& mesh, const EdgeNeighbourhood& e) {
    if (mesh.baffle_triangles == 0) return true;  // regions' interfaces alone: nothing to sort out
    const auto baffles = [&](const std::vector<TriangleId>& from, std::vector<TriangleId>& to) {
        to.clear();
        for (TriangleId t : from)
            if (mesh.is_baffle(t)) to.push_back(t);
    };
    baffles(e.triangles_shared, baffles_ab_);
    baffles(e.triangles_only_a, baffles_a_);
    baffles(e.triangles_only_b, baffles_b_);
    const bool a_on_baffle = !baffles_ab_.empty() || !baffles_a_.empty();
    const bool b_on_baffle = !baffles_ab_.empty() || !baffles_b_.empty();
    if (!a_on_baffle || !b_on_baffle) return true;  // nothing of a baffle merges
    // An edge joining two baffle vertices through the volume, or one where baffles meet.
    if (baffles_ab_.empty() || baffles_ab_.size() > 2) return false;
    // Edge vx of the baffles is on their free border if one baffle triangle of v holds it
    // (`around`: v's baffle triangles but those of ab, which hold both ends).
    const auto uses = [&](const std::vector<TriangleId>& around, VertexId x) {
        return holding(mesh, around, x) + holding(mesh, baffles_ab_, x);
    };
    const auto on_border = [&](const std::vector<TriangleId>& around, VertexId v) {
        const std::vector<TriangleId>* lists[] = {&around, &baffles_ab_};
        for (const auto* list : lists)
            for (TriangleId t : *list)
                for (VertexId x : mesh.triangles[t])
                    if (x != v && uses(around, x) == 1) return true;
        return false;
    };
    // ω: both ends on the free border, ab not on it.
    if (baffles_ab_.size() == 2 && on_border(baffles_a_, e.a) && on_border(baffles_b_, e.b)) return false;
    // Edge ωc of Lk(a) ∩ Lk(b) (Lk(ab) has no edges): triangle abc, ac and bc on the border.
    for (TriangleId t : baffles_ab_) {
        VertexId c[2];
        others(mesh.triangles[t], e.a, e.b, c);
        if (uses(baffles_a_, c[0]) == 1 && uses(baffles_b_, c[0]) == 1) return false;
    }
    for (TriangleId t : baffles_b_) {
        VertexId xb[2];
        others(mesh.triangles[t], e.b, e.b, xb);
        // A vertex of Lk(a) ∩ Lk(b) outside Lk(ab).
        for (VertexId x : xb)
            if (uses(baffles_a_, x) > 0 && holding(mesh, baffles_ab_, x) == 0) return false;
        // Edge xy of Lk(a) ∩ Lk(b).
        for (TriangleId s : baffles_a_) {
            VertexId xa[2];
            others(mesh.triangles[s], e.a, e.a, xa);
            if ((xa[0] == xb[0] && xa[1] == xb[1]) || (xa[0] == xb[1] && xa[1] == xb[0])) return false;
        }
    }
    return true;
}

bool LinkCondition::holds_in(const WorkingMesh& mesh, const EdgeNeighbourhood& e) {
    const VertexId a = e.a, b = e.b;
    if (stamp_.size() < mesh.points.size()) stamp_.resize(mesh.points.size(), 0);
    base_ += 2;
    if (base_ < 2) {  // wrapped: old stamps could collide
        std::fill(stamp_.begin(), stamp_.end(), 0);
        base_ = 2;
    }
    const std::uint32_t in_a = base_, in_ab = base_ + 1;
    const auto in_link_a = [&](VertexId x) { return stamp_[x] >= in_a; };

    // Vertices of Lk(a) without b, then those of Lk(ab): the far edges of the tets around ab.
    for (TetId t : e.only_a)
        for (VertexId x : mesh.tets[t])
            if (x != a) stamp_[x] = in_a;
    for (TetId t : e.shared)
        for (VertexId x : mesh.tets[t])
            if (x != a && x != b) stamp_[x] = in_ab;

    // Lk(a) ∩ Lk(b) ⊆ Lk(ab), vertices. The virtual vertex ω is in Lk(v) when v is on the
    // boundary, and in Lk(ab) when ab is a boundary edge.
    const bool a_on_boundary = !e.triangles_shared.empty() || !e.triangles_only_a.empty();
    const bool b_on_boundary = !e.triangles_shared.empty() || !e.triangles_only_b.empty();
    if (a_on_boundary && b_on_boundary && e.triangles_shared.empty()) return false;
    for (TetId t : e.only_b)
        for (VertexId x : mesh.tets[t])
            if (x != b && stamp_[x] == in_a) return false;

    // Edges and triangles of Lk(b) from the tets around b alone (faces xyz of tets bxyz), looked
    // up in Lk(a) only when all their corners are vertices of Lk(a).
    for (TetId t : e.only_b) {
        const std::array<VertexId, 3> f = face_without(mesh.tets[t], b);
        for (int i = 0; i < 3; ++i) {
            const VertexId x = f[i], y = f[(i + 1) % 3];
            if (!in_link_a(x) || !in_link_a(y)) continue;
            // Lk(ab) holds edge xy when the tet abxy exists.
            if (stamp_[x] == in_ab && stamp_[y] == in_ab) {
                bool around_ab = false;
                for (TetId s : e.shared) around_ab = around_ab || holds_both(face_without(mesh.tets[s], a), x, y);
                if (around_ab) continue;
            }
            for (TetId s : e.only_a)
                if (holds_both(face_without(mesh.tets[s], a), x, y)) return false;
        }
        if (in_link_a(f[0]) && in_link_a(f[1]) && in_link_a(f[2])) {
            for (TetId s : e.only_a)
                if (same_set(face_without(mesh.tets[s], a), f)) return false;
        }
    }

    // The cone over the boundary: edge ωx of Lk(v) for every boundary triangle vx.. (x not the
    // other end), in Lk(ab) for boundary triangles abx; triangle ωxy for boundary triangles vxy.
    if (a_on_boundary && b_on_boundary) {
        const auto in_shared_triangle = [&](VertexId x) {
            for (TriangleId s : e.triangles_shared)
                if (has_corner(mesh.triangles[s], x)) return true;
            return false;
        };
        const auto in_triangles_of_a = [&](VertexId x) {
            for (const auto* list : {&e.triangles_shared, &e.triangles_only_a})
                for (TriangleId s : *list)
                    if (has_corner(mesh.triangles[s], x)) return true;
            return false;
        };
        for (TriangleId t : e.triangles_only_b) {
            VertexId xs[2];
            const int k = others(mesh.triangles[t], a, b, xs);
            for (int i = 0; i < k; ++i)
                if (in_triangles_of_a(xs[i]) && !in_shared_triangle(xs[i])) return false;
        }
        for (TriangleId t : e.triangles_only_b) {
            VertexId xb[2];
            others(mesh.triangles[t], b, b, xb);
            for (TriangleId s : e.triangles_only_a) {
                VertexId xa[2];
                others(mesh.triangles[s], a, a, xa);
                if ((xa[0] == xb[0] && xa[1] == xb[1]) || (xa[0] == xb[1] && xa[1] == xb[0])) return false;
            }
        }
    }
    return true;
}

}  // namespace ptet
