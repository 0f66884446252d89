// glider-ident added-mass: the diagonal added mass of a hull file by strip theory (paper eq. 15,
// 17-20) beside Lamb's equivalent spheroid and the hull file's reference table (the paper's Table 3 for
// the UPPGlider, Prestero's for the REMUS 100); optionally a vehicle-file
// fragment. Method and file format: docs/identification.md, section 1.
#include <fmt/core.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "model/identification/added_mass.h"
#include "model/identification/hull_geometry.h"
#include "model/vehicle_params.h"

namespace glider::ident {

namespace {

namespace gi = glider::model::identification;
using glider::model::AddedMass;
using glider::model::AddedMassReference;

struct AddedMassOptions {
  std::string hull;
  std::string reference = "cb";
  std::string convention = "physical";
  std::string out;
};

const char* shape_name(gi::HullShape s) {
  switch (s) {
    case gi::HullShape::kCappedCylinder: return "capped cylinder";
    case gi::HullShape::kMyring: return "Myring profile";
    case gi::HullShape::kSpheroid: return "prolate spheroid";
    case gi::HullShape::kTable: return "tabulated profile";
  }
  return "?";
}

const char* orientation_name(gi::FinOrientation o) {
  switch (o) {
    case gi::FinOrientation::kHorizontal: return "horizontal";
    case gi::FinOrientation::kVertical: return "vertical";
    case gi::FinOrientation::kCruciform: return "cruciform";
  }
  return "?";
}

void write_fragment(const std::string& path, const AddedMassOptions& o, const gi::HullGeometry& hull,
                    const AddedMass& am, const AddedMass& lamb) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  const bool nose = am.reference == AddedMassReference::kNose;
  f << "# Added mass of " << o.hull << " by glider-ident added-mass: strip theory (paper eq. 15, 17-20),\n"
    << "# fin convention '" << o.convention << "' (docs/identification.md section 1). Paste under the vehicle file.\n"
    << "# Lamb equivalent spheroid, for comparison: "
    << fmt::format("X_udot {:.6g}, Y_vdot = Z_wdot {:.6g}, M_qdot = N_rdot {:.6g}\n", lamb.X_udot, lamb.Y_vdot,
                   lamb.M_qdot);
  f << "added_mass:\n"
    << "  reference: " << (nose ? "nose" : "centre_of_buoyancy")
    << (nose ? "   # moments about the nose tip (eq. 19); the loader shifts them to the CB\n"
             : "   # moments about the centre of buoyancy (the body origin)\n")
    << fmt::format("  nose_to_cb: {{value: {:.6f}, unit: m}}   # CB behind the nose tip ({})\n", am.nose_to_cb,
                   hull.has_x_cb ? "given in the hull file" : "centroid of the hull volume")
    << fmt::format("  X_udot: {{value: {:.10g}, unit: kg}}\n", am.X_udot)
    << fmt::format("  Y_vdot: {{value: {:.10g}, unit: kg}}\n", am.Y_vdot)
    << fmt::format("  Z_wdot: {{value: {:.10g}, unit: kg}}\n", am.Z_wdot)
    << fmt::format("  K_pdot: {{value: {:.10g}, unit: kg m^2/rad}}\n", am.K_pdot)
    << fmt::format("  M_qdot: {{value: {:.10g}, unit: kg m^2/rad}}\n", am.M_qdot)
    << fmt::format("  N_rdot: {{value: {:.10g}, unit: kg m^2/rad}}\n", am.N_rdot);
  if (nose) {
    // The loader's shift M_cb = M_nose - x_cb^2 Z_wdot assumes the strips' centroid at the CB;
    // finned strips move it, so say what the exact value about the CB is.
    const auto conv = o.convention == "paper" ? gi::FinConvention::kPaperEq19 : gi::FinConvention::kPhysical;
    const AddedMass cb = gi::strip_theory_added_mass(hull, AddedMassReference::kCentreOfBuoyancy, conv);
    const double x2 = am.nose_to_cb * am.nose_to_cb;
    f << fmt::format("# WARNING: the loader shifts these to the CB by the parallel-axis rule, giving M_qdot {:.6g}, N_rdot {:.6g};\n"
                     "# integrated about the CB (exact: use --reference cb) they are M_qdot {:.6g}, N_rdot {:.6g}.\n",
                     am.M_qdot - x2 * am.Z_wdot, am.N_rdot - x2 * am.Y_vdot, cb.M_qdot, cb.N_rdot);
  }
  if (!f) throw std::runtime_error("error writing '" + path + "'");
}

void run(const AddedMassOptions& o) {
  AddedMassReference ref;
  if (o.reference == "cb") {
    ref = AddedMassReference::kCentreOfBuoyancy;
  } else if (o.reference == "nose") {
    ref = AddedMassReference::kNose;
  } else {
    throw std::runtime_error("--reference must be cb or nose (got '" + o.reference + "')");
  }
  gi::FinConvention conv;
  if (o.convention == "physical") {
    conv = gi::FinConvention::kPhysical;
  } else if (o.convention == "paper") {
    conv = gi::FinConvention::kPaperEq19;
  } else {
    throw std::runtime_error("--convention must be physical or paper (got '" + o.convention + "')");
  }
  gi::HullGeometry hull;
  try {
    hull = gi::load_hull_geometry(o.hull);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  const double vol = gi::hull_volume(hull);
  const double x_cb = gi::centre_of_buoyancy(hull);
  const AddedMass am = gi::strip_theory_added_mass(hull, ref, conv);
  const AddedMass lamb = gi::lamb_spheroid_added_mass(hull, ref);
  const gi::ReferenceTable* table = hull.reference ? &*hull.reference : nullptr;
  // Strip theory the way the reference table was computed (its point and fin convention).
  const AddedMass like =
      table ? gi::strip_theory_added_mass(
                  hull, table->about_nose ? AddedMassReference::kNose : AddedMassReference::kCentreOfBuoyancy,
                  table->paper_fin_convention ? gi::FinConvention::kPaperEq19 : gi::FinConvention::kPhysical)
            : am;

  fmt::print("glider-ident added-mass: {}\n", o.hull);
  fmt::print("hull: {}, l = {:.5f} m, D_b1 = {:.5f} m, volume = {:.6f} m^3 ({:.3f} kg of water), x_cb = {:.4f} m "
             "from the nose ({})\n",
             shape_name(hull.shape), hull.length(), hull.main_diameter(), vol, vol * hull.rho, x_cb,
             hull.has_x_cb ? "given" : "volume centroid");
  for (const auto& f : hull.fins) {
    fmt::print("fins: {} ({}), a_fin = {:.4f} m, x = {:.4f} .. {:.4f} m\n", f.name, orientation_name(f.orientation),
               f.a_fin, f.x_leading_edge, f.x_leading_edge + f.chord);
  }
  fmt::print("moments about the {}; fin convention {}\n",
             ref == AddedMassReference::kNose ? "nose tip" : fmt::format("centre of buoyancy (x = {:.4f} m)", x_cb),
             o.convention);
  if (table) {
    fmt::print("reference table: {} (about the {}, fin convention {})\n", table->name,
               table->about_nose ? "nose tip" : "centre of buoyancy", table->paper_fin_convention ? "paper" : "physical");
  }
  fmt::print("\n");
  if (table) {
    fmt::print("{:<7} {:<11} {:>13} {:>13} | {:>15} {:>14} {:>8}\n", "term", "unit", "strip theory", "Lamb spheroid",
               "strip as table", "reference", "diff");
  } else {
    fmt::print("{:<7} {:<11} {:>13} {:>13}\n", "term", "unit", "strip theory", "Lamb spheroid");
  }
  struct Row {
    const char* name;
    const char* unit;
    double AddedMass::*field;
    std::optional<double> gi::ReferenceTable::*ref;
  };
  const Row rows[] = {{"X_udot", "kg", &AddedMass::X_udot, &gi::ReferenceTable::X_udot},
                      {"Y_vdot", "kg", &AddedMass::Y_vdot, &gi::ReferenceTable::Y_vdot},
                      {"Z_wdot", "kg", &AddedMass::Z_wdot, &gi::ReferenceTable::Z_wdot},
                      {"K_pdot", "kg m^2/rad", &AddedMass::K_pdot, &gi::ReferenceTable::K_pdot},
                      {"M_qdot", "kg m^2/rad", &AddedMass::M_qdot, &gi::ReferenceTable::M_qdot},
                      {"N_rdot", "kg m^2/rad", &AddedMass::N_rdot, &gi::ReferenceTable::N_rdot}};
  for (const auto& r : rows) {
    fmt::print("{:<7} {:<11} {:>13.7g} {:>13.7g}", r.name, r.unit, am.*r.field, lamb.*r.field);
    if (table) {
      const std::optional<double>& p = (*table).*r.ref;
      const double sv = like.*r.field;
      if (p) fmt::print(" | {:>15.7g} {:>14.10g} {:>+7.2f}%", sv, *p, 100.0 * (sv / *p - 1.0));
      else fmt::print(" | {:>15.7g} {:>14} {:>8}", sv, "-", "");
    }
    fmt::print("\n");
  }
  fmt::print("\nX_udot: eq. 15 with alpha_f = {:.6g}{}. Lamb: spheroid of the hull's length and volume.\n",
             hull.alpha_f > 0.0 ? hull.alpha_f : gi::lamb_factors_from_ratio(hull.length() / hull.main_diameter()).k1,
             hull.alpha_f > 0.0 ? " (hull file)" : " (Lamb k1 of l/D_b1)");
  if (table) {
    fmt::print("Right of '|': strip theory about the table's point with its fin convention, against the hull "
               "file's reference table.\n");
  }
  if (!o.out.empty()) {
    write_fragment(o.out, o, hull, am, lamb);
    fmt::print("wrote {}\n", o.out);
  }
}

}  // namespace

void add_added_mass_command(CLI::App& app) {
  auto opts = std::make_shared<AddedMassOptions>();
  auto* cmd = app.add_subcommand("added-mass",
                                 "Added mass from hull geometry: strip theory (eq. 15-20) vs Lamb's spheroid vs the hull file's reference table");
  cmd->add_option("--hull", opts->hull, "hull geometry file (YAML, docs/identification.md)")->required();
  cmd->add_option("--reference", opts->reference, "point the added inertia is about: cb (default) or nose");
  cmd->add_option("--convention", opts->convention,
                  "fin strips: physical (default: horizontal fins load Z_w, M_q) or paper (eq. 19 as printed)");
  cmd->add_option("--out", opts->out, "write a vehicle-file fragment (YAML) here");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace glider::ident
