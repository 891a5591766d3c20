// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh: the command-line front end. Each subcommand lives in its own header (cmd_*.h) so that
// the tool stays one translation unit: CGAL headers are expensive to compile.

#include "cli_common.h"

#ifdef LDC_HAS_HDF5
#include <hdf5.h>
#endif

#include <csignal>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "cmd_check.h"
#include "cmd_improve.h"
#include "cmd_info.h"
#include "cmd_mesh.h"
#include "cmd_mesh_2.h"
#include "cmd_version.h"

namespace {

void usage(std::ostream& out)
{
  out << "usage: ldcmesh COMMAND [options]\n"
         "commands:\n"
         "  info IMAGE [--json]             what is in a label image\n"
         "  mesh IMAGE -o OUT.{mesh,vtu}    tetrahedral mesh of a 3D label image\n"
         "  mesh2d IMAGE -o OUT.{mesh,vtu,svg}  triangle mesh of a 2D label image\n"
         "  check MESH IMAGE                validate a mesh against its image\n"
         "  improve IN.mesh -o OUT.mesh     improve the worst tetrahedra of a labelled mesh\n"
         "  help                            this text\n"
         "  --version                       versions of ldcmesh, CGAL, Eigen and TBB\n"
         "Run 'ldcmesh COMMAND --help' for the options of a command.\n";
}

} // namespace

int main(int argc, char** argv)
{
  using namespace ldcmesh;
  if(argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string cmd = argv[1];
  // A file size limit (ulimit -f) must end in a write error and the temporary's removal, not in
  // the default action of SIGXFSZ (death, leaving the partial file).
  std::signal(SIGXFSZ, SIG_IGN);
#ifdef LDC_HAS_HDF5
  // HDF5 closes itself at exit and, after a corrupt file it could not close, prints "HDF5:
  // infinite loop closing library" below the one-line error. ldcmesh closes every HDF5 file it
  // opens before it exits, so that clean-up has nothing to do.
  H5dont_atexit();
#endif
  try {
    if(cmd == "help" || cmd == "--help" || cmd == "-h") {
      usage(std::cout);
      return 0;
    }
    if(cmd == "--version" || cmd == "version") {
      print_versions(std::cout);
      return 0;
    }
    if(cmd == "info") return cmd_info(argc - 1, argv + 1);
    if(cmd == "mesh") return cmd_mesh(argc - 1, argv + 1);
    if(cmd == "mesh2d") return cmd_mesh_2(argc - 1, argv + 1);
    if(cmd == "check") return cmd_check(argc - 1, argv + 1);
    if(cmd == "improve") return cmd_improve(argc - 1, argv + 1);
    std::cerr << "ldcmesh: unknown command '" << cmd << "' (try 'ldcmesh help')\n";
    return 2;
  } catch(const Usage_error& e) {
    std::cerr << "ldcmesh " << cmd << ": " << e.what() << "\n";
    return 2;
  } catch(const std::bad_alloc&) {
    std::cerr << "ldcmesh " << cmd << ": out of memory\n";
    return 1;
  } catch(const std::exception& e) {
    std::cerr << "ldcmesh " << cmd << ": " << e.what() << "\n";
    return 1;
  }
}
