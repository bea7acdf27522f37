#include <iostream>
#include <memory>

#include "bsgen/mesh/mesh_projection.hpp"
#include "commands.hpp"

namespace bsgen::cli {

Action add_convert_command(CLI::App& app, const Common& common) {
  struct State {
    std::string in, out;
    LoadArgs load;
  };
  auto s = std::make_shared<State>();
  auto* conv = app.add_subcommand("convert", "read a mesh and write the repaired mesh as .14, .msh or .vtu");
  conv->add_option("mesh", s->in, "input mesh")->required();
  conv->add_option("-o,--output", s->out, "output mesh (.14, .msh or .vtu; .vtu is written in metres)")->required();
  add_load_options(conv, s->load);
  return [s, &common] {
    check_readable_file(s->in, "mesh");
    Diagnostics diag;
    const auto lm = io::load_mesh(s->in, load_options(s->load), diag);
    print_warnings(diag, common);
    // The repaired mesh: in metres for .vtu, else in the file's coordinates (longitudes in its own convention).
    write_mesh(lower_ext(s->out) == ".vtu" ? lm.metric : in_file_longitudes(lm.input), s->out);
    if (!common.quiet) std::cout << "wrote " << s->out << "\n";
    return 0;
  };
}

} // namespace bsgen::cli
