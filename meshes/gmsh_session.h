#pragma once
/// Internal to meshes/: the gmsh API keeps one global model, so each use of it opens a session
/// that initialises gmsh quietly and always finalises it.
#include <gmsh.h>

namespace geohazard::meshes {

class GmshSession {
 public:
  GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 1);
    gmsh::option::setNumber("General.NumThreads", 1);
  }
  ~GmshSession() { gmsh::finalize(); }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

}  // namespace geohazard::meshes
