// URDF geometry to Shapes: primitives and assimp meshes (cached, hashed into the model).
#include "scene/load_internal.h"

namespace pg::scene::internal {

Shape ConvertGeometry(const urdf::GeometrySharedPtr& g, const fs::path& urdf_dir, MeshCache* meshes,
                      const std::string& where) {
  if (!g) Fail(where, "missing <geometry>");
  Shape s;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      auto b = std::static_pointer_cast<urdf::Box>(g);
      s.kind = ShapeKind::kBox;
      s.box_size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      if (!(s.box_size.array() > 0).all()) Fail(where, "box size must be positive");
      for (int i = 0; i < 3; ++i) CheckRange(s.box_size[i], 1e-6, kMaxLength, where, "box size");
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.kind = ShapeKind::kSphere;
      s.radius = std::static_pointer_cast<urdf::Sphere>(g)->radius;
      if (!(s.radius > 0)) Fail(where, "sphere radius must be positive");
      CheckRange(s.radius, 1e-6, kMaxLength, where, "sphere radius");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      auto c = std::static_pointer_cast<urdf::Cylinder>(g);
      s.kind = ShapeKind::kCylinder;
      s.radius = c->radius;
      s.length = c->length;
      if (!(s.radius > 0) || !(s.length > 0)) Fail(where, "cylinder radius and length must be positive");
      CheckRange(s.radius, 1e-6, kMaxLength, where, "cylinder radius");
      CheckRange(s.length, 1e-6, kMaxLength, where, "cylinder length");
      break;
    }
    case urdf::Geometry::MESH: {
      auto m = std::static_pointer_cast<urdf::Mesh>(g);
      s.kind = ShapeKind::kMesh;
      for (double v : {m->scale.x, m->scale.y, m->scale.z}) CheckRange(v, 1e-6, kMaxMeshScale, where, "mesh scale");
      s.mesh_file = meshes->Resolve(m->filename, urdf_dir, where);
      s.mesh = meshes->Load(s.mesh_file, Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z), where);
      break;
    }
    default:
      Fail(where, "unsupported geometry type");
  }
  return s;
}

}  // namespace pg::scene::internal
