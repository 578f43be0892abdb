#include "coverage_reference.hpp"

#include <cmath>

namespace fleet::coverage::reference {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::int64_t sq(std::int64_t v) { return v * v; }

}  // namespace

std::int64_t snap(float v) { return std::llround(static_cast<double>(v) * static_cast<double>(kLatticePerMetre)); }

std::int64_t half_cell_lattice(int cells_per_side) {
    return (static_cast<std::int64_t>(kSideM) * kLatticePerMetre) / (2 * static_cast<std::int64_t>(cells_per_side));
}

double centre_m(int cells_per_side, int index) {
    return (static_cast<double>(index) + 0.5) * (kSideM / static_cast<double>(cells_per_side));
}

std::int64_t centre_lattice(int cells_per_side, int index) {
    return (2 * static_cast<std::int64_t>(index) + 1) * half_cell_lattice(cells_per_side);
}

double density(const Signal* signals, std::size_t signal_count, double x_m, double y_m) {
    double phi = 0.0;
    for (std::size_t k = 0; k < signal_count; ++k) {
        const double sigma = static_cast<double>(signals[k].sigma_m);
        const double dx = x_m - static_cast<double>(signals[k].x_m);
        const double dy = y_m - static_cast<double>(signals[k].y_m);
        const double var = sigma * sigma;
        phi += std::exp(-(dx * dx + dy * dy) / (2.0 * var)) / (2.0 * kPi * var);
    }
    return phi;
}

void reference_neighbours(const ReferenceInput& in, std::vector<Site>& out) {
    const Site self{in.self_id, snap(in.x_m), snap(in.y_m)};
    const std::int64_t rc = snap(in.params.comm_radius_m);
    out.clear();
    for (std::size_t j = 0; j < in.other_count; ++j) {
        const Site other{in.others[j].id, snap(in.others[j].x_m), snap(in.others[j].y_m)};
        if (in.params.mode == NeighbourMode::Range && sq(other.x - self.x) + sq(other.y - self.y) > sq(rc)) continue;
        out.push_back(other);
    }
}

std::vector<Site> reference_neighbours(const ReferenceInput& in) {
    std::vector<Site> out;
    reference_neighbours(in, out);
    return out;
}

bool reference_in_cell(const Site& self, const Site* neighbours, std::size_t neighbour_count, std::int64_t rs,
                       std::int64_t qx, std::int64_t qy) {
    const std::int64_t d_self = sq(qx - self.x) + sq(qy - self.y);
    if (d_self > sq(rs)) return false;
    for (std::size_t j = 0; j < neighbour_count; ++j) {
        const std::int64_t d_other = sq(qx - neighbours[j].x) + sq(qy - neighbours[j].y);
        if (d_self > d_other) return false;
        if (d_self == d_other && !(self.id < neighbours[j].id)) return false;
    }
    return true;
}

void reference_cell(const ReferenceInput& in, ReferenceCell& out) {
    const int n = in.cells_per_side;
    const double h = kSideM / static_cast<double>(n);
    const Site self{in.self_id, snap(in.x_m), snap(in.y_m)};
    const std::int64_t rs = snap(in.params.sensing_radius_m);
    const double beta = static_cast<double>(in.params.beta);
    const double lambda = static_cast<double>(in.params.lambda_per_m2);
    const double x = static_cast<double>(in.x_m);
    const double y = static_cast<double>(in.y_m);

    out.cells_per_side = n;
    out.member.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
    reference_neighbours(in, out.neighbours);
    out.points = 0;

    double mass = 0.0;
    double sum_x = 0.0;
    double sum_y = 0.0;
    for (int r = 0; r < n; ++r) {
        const std::int64_t qy = centre_lattice(n, r);
        const double qy_m = centre_m(n, r);
        for (int c = 0; c < n; ++c) {
            const std::int64_t qx = centre_lattice(n, c);
            if (!reference_in_cell(self, out.neighbours.data(), out.neighbours.size(), rs, qx, qy)) continue;
            out.member[static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)] = 1;
            ++out.points;
            const double qx_m = centre_m(n, c);
            const double d2 = (qx_m - x) * (qx_m - x) + (qy_m - y) * (qy_m - y);
            const double w = 2.0 * beta * lambda * std::exp(-lambda * d2) *
                             density(in.signals, in.signal_count, qx_m, qy_m) * h * h;
            mass += w;
            sum_x += w * qx_m;
            sum_y += w * qy_m;
        }
    }
    out.mass = mass;
    out.centroid_x_m = mass > 0.0 ? sum_x / mass : x;
    out.centroid_y_m = mass > 0.0 ? sum_y / mass : y;
}

ReferenceCell reference_cell(const ReferenceInput& in) {
    ReferenceCell out;
    reference_cell(in, out);
    return out;
}

}  // namespace fleet::coverage::reference
