#pragma once
// A scene: the surfaces the arm can touch, and the contact geometry of its tool (docs/contact.md).
// Structure only, no Simbody: the plant builds Simbody's contact surfaces from it (Plant.h).
//
// Frames and units: the base frame W of the model, SI. A surface's material follows Simbody's
// ContactMaterial: stiffness k (Pa, the plane-strain modulus E/(1 − ν²) of Hertz contact),
// Hunt–Crossley dissipation c (s/m), static, dynamic and viscous friction μ_s, μ_d (−) and μ_v
// (s/m). Hertz's law and the friction law of these parameters are in ContactLaw.h.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace osclab {

struct ContactMaterial {
    double stiffness = 1e7;    ///< k, Pa: (1e3, 1e12]
    double dissipation = 0.5;  ///< c, s/m: [0, 100]
    double mu_static = 0.4;    ///< μ_s: [0, 5], ≥ μ_d
    double mu_dynamic = 0.3;   ///< μ_d: [0, 5]
    double mu_viscous = 0.0;   ///< μ_v, s/m: [0, 100]
};

enum class SurfaceKind {
    Table,  ///< a horizontal half-space whose top is at height z = `height`
    Plane,  ///< a half-space through `point` with outward unit `normal`
    Box,    ///< a box at `center`, `half` its half-sizes along the axes of R_WB = `rotation`
};
/// "table", "plane", "box".
std::string surfaceKindName(SurfaceKind kind);

struct Surface {
    std::string name;  ///< unique in the scene: "table", "ramp"
    SurfaceKind kind = SurfaceKind::Table;
    double height = 0.0;                                     ///< Table: z of its top, m
    Eigen::Vector3d point = Eigen::Vector3d::Zero();         ///< Plane: a point on it, m
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();       ///< Plane: outward, unit
    Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< Box, m
    Eigen::Vector3d half = Eigen::Vector3d::Constant(0.1);   ///< Box: half-sizes, m
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< Box: R_WB
    ContactMaterial material;

    /// The outward normal of a half-space surface (Table: +z), unit.
    Eigen::Vector3d halfSpaceNormal() const;
    /// A point on a half-space surface's boundary.
    Eigen::Vector3d halfSpacePoint() const;
    /// The signed distance of p_W from the surface (> 0 outside), m: exact for the half-spaces,
    /// the box's signed distance for a box.
    double signedDistance(const Eigen::Vector3d& p_W) const;
    /// The outward unit normal of the surface at the point nearest p_W (a box's face normal for a
    /// point inside it or above a face; the direction from its edge or corner otherwise).
    Eigen::Vector3d outwardNormal(const Eigen::Vector3d& p_W) const;
};

/// The tool's contact geometry: a sphere centred at the operational point, or `offset` beyond
/// it along the tool's z axis (a tool whose contact is not at the operational point: its normal
/// force then has a moment about the tip unless the tool's axis is along the surface's normal),
/// or a ring of spheres (a flat tool, whose face a surface's pressure turns flat against it).
struct ToolContact {
    double radius = 0.01;  ///< m: (1e-4, 0.5]
    double offset = 0.0;   ///< m along the tool's z: [-0.5, 0.5]
    /// A flat tool: `count` spheres on a circle of radius `ring` about the tool's z axis, at
    /// `offset` (0: one sphere on the axis). ring [0, 0.5] m; count 3 to 12 (default 3).
    double ring = 0.0;
    int count = 3;
    ContactMaterial material;  ///< stiffness defaults to steel's; friction and dissipation to the
                               ///< first surface's (so that the pair's are the surface's)
    bool material_given = false;
};

struct Scene {
    /// The most surfaces a scene file may hold: contact is tested against each at every
    /// integrator step (no broad phase), so a scene of thousands would simulate at a crawl.
    static constexpr std::size_t kMaxSurfaces = 256;
    std::string source_file;  ///< empty: built in code
    std::string name;
    ToolContact tool;
    std::vector<Surface> surfaces;
    /// Simbody's friction transition velocity v_t (m/s): below it friction rises from 0 (no
    /// stiction state): (1e-6, 1].
    double transition_velocity = 1e-3;

    bool empty() const { return surfaces.empty(); }
    /// The surface named `name`; throws std::invalid_argument naming the scene's surfaces.
    const Surface& surface(const std::string& name) const;
};

/// A scene from a YAML file (docs/contact.md gives the format):
///   name: table
///   tool: {radius: 0.01, stiffness: 2e11}
///   surfaces:
///     - {name: table, type: table, height: 0.0, stiffness: 1e7, dissipation: 0.5,
///        mu_static: 0.4, mu_dynamic: 0.3, mu_viscous: 0}
///     - {name: ramp, type: plane, point: [0.5, 0, 0], normal: [0, -0.26, 0.97]}
///     - {name: block, type: box, center: [0.5, 0.2, 0.1], half: [0.1, 0.1, 0.1], rpy: [0,0,0]}
/// Every value is checked (its range above); a typo or a bad value is one ModelError line
/// naming the file, line and key.
Scene loadScene(const std::string& path);
/// The same from text; `origin` names it in messages.
Scene parseScene(const std::string& text, const std::string& origin);

/// The tool's material completed: friction and dissipation copied from the first surface unless
/// the scene gave the tool a material of its own.
ContactMaterial toolMaterial(const Scene& scene);

}  // namespace osclab
