#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"

namespace hot::cli {

void add_energy_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("energy",
                         "Evaluate the HOT energy of a star combination on a given mesh (plain Appendix A\n"
                         "sums, or the density HOT/|M|), optionally with its gradient in every position and weight.");
  struct Options {
    std::string mesh, weights, stars, energy = "hot22";
    int star = -1;
    bool json = false, grad = false, density = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->mesh, "Mesh file (.mesh[+.sol], .off, .obj, .ply, .stl, .node/.ele)")->required();
  cmd->add_option("--weights", opt->weights, "Weights file (.sol), overriding the mesh's sibling .sol");
  cmd->add_option("--star", opt->star, "Hodge star k (0..d; default d)")->check(CLI::Range(0, 3));
  cmd->add_option("--stars", opt->stars, "Weighted combination of stars, e.g. 0:1,2:0.5 (overrides --star)");
  cmd->add_option("--energy", opt->energy, "hot22 (W2, Appendix A) | hot11 (W1, Appendix B)")
      ->check(CLI::IsMember({"hot22", "hot11"}))
      ->capture_default_str();
  cmd->add_flag("--density", opt->density, "The density HOT/|M| (what hot optimize minimises, without ghost vertices)");
  cmd->add_flag("--grad", opt->grad, "Also the gradient in every vertex position and weight");
  cmd->add_flag("--json", opt->json,
                "Print one JSON object: energy, and with --grad grad_positions (n rows) and grad_weights (n values)");
  cmd->callback([opt] {
    ReadOptions ro;
    ro.weights_file = opt->weights;
    const Mesh mesh = read_mesh(opt->mesh, ro);
    validate_mesh(mesh, opt->mesh);
    StarMix mix = select_stars(opt->star, opt->stars, mesh.dim);
    mix.energy = parse_hot_energy(opt->energy);
    EnergyOptions eo;
    eo.grad_positions = eo.grad_weights = opt->grad;
    const EnergyResult r = opt->density ? hot_density(mesh, mix, eo) : hot_energy(mesh, mix, eo);
    if (!opt->json) {
      std::string stars;  // "*1" or "1 *0 + 0.5 *2"
      for (int k = 0; k <= mesh.dim; ++k) {
        const double c = mix.star_weight[size_t(k)];
        if (c == 0) continue;
        char term[48];
        if (c == 1)
          std::snprintf(term, sizeof term, "*%d", k);
        else
          std::snprintf(term, sizeof term, "%g *%d", c, k);
        stars += (stars.empty() ? "" : " + ") + std::string(term);
      }
      if (stars.find('+') != std::string::npos) stars = "(" + stars + ")";
      std::printf("%s: %s-%s%s = %.17g\n", opt->mesh.c_str(), stars.c_str(), to_string(mix.energy),
                  opt->density ? " / |M|" : "", r.energy);
      return;
    }
    nlohmann::json stars = nlohmann::json::object();
    for (int k = 0; k <= mesh.dim; ++k) stars["star" + std::to_string(k)] = mix.star_weight[size_t(k)];
    nlohmann::json out = {
        {"energy", r.energy}, {"kind", to_string(mix.energy)}, {"density", opt->density}, {"stars", stars}};
    if (opt->grad) {
      nlohmann::json gx = nlohmann::json::array();
      const size_t a = size_t(mesh.ambient_dim);
      for (size_t i = 0; i < r.grad_weights.size(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (size_t c = 0; c < a; ++c) row.push_back(r.grad_positions[a * i + c]);
        gx.push_back(row);
      }
      out["grad_positions"] = gx;
      out["grad_weights"] = r.grad_weights;
    }
    std::cout << out.dump(2) << "\n";
  });
}

}  // namespace hot::cli
