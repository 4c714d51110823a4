// One-off commands for plain meshes: `proxycook hull IN -o OUT` and `proxycook mass IN`.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/cook_option_cli.h"
#include "export/mesh_writer.h"
#include "hull/hull.h"
#include "io/mesh_files.h"
#include "mass/mass.h"
#include "mass/mesh_topology.h"

namespace proxycook::cli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

Json vec3Json(Vec3 v) { return Json::array({v.x, v.y, v.z}); }

Json massJson(const MassProperties& mass) {
    Json inertia = Json::array();
    for (const auto& row : mass.inertia.rows)
        inertia.push_back(Json::array({row[0], row[1], row[2]}));
    const Quat& q = mass.principal_orientation;
    return Json{{"volume", mass.volume},
                {"mass", mass.mass},
                {"centerOfMass", vec3Json(mass.center_of_mass)},
                {"inertia", inertia},
                {"inertiaDiagonal", vec3Json(mass.principal_moments)},
                {"inertiaOrientation", Json::array({q.x, q.y, q.z, q.w})}};
}

void printMass(const MassProperties& mass, double density) {
    const Vec3& c = mass.center_of_mass;
    const Vec3& p = mass.principal_moments;
    const Quat& q = mass.principal_orientation;
    std::printf("volume              %.9g\n", mass.volume);
    std::printf("mass                %.9g kg (density %.9g)\n", mass.mass, density);
    std::printf("centerOfMass        %.9g %.9g %.9g\n", c.x, c.y, c.z);
    for (int r = 0; r < 3; ++r) {
        std::printf("%-20s%.9g %.9g %.9g\n", r == 0 ? "inertia" : "", mass.inertia.rows[r][0], mass.inertia.rows[r][1],
                    mass.inertia.rows[r][2]);
    }
    std::printf("inertiaDiagonal     %.9g %.9g %.9g\n", p.x, p.y, p.z);
    std::printf("inertiaOrientation  %.9g %.9g %.9g %.9g\n", q.x, q.y, q.z, q.w);
}

class MassCommand final : public Command {
public:
    void registerOn(CLI::App& app) override {
        sub_ = app.add_subcommand("mass",
                                  "Volume, centre of mass and inertia of a closed, consistently oriented mesh "
                                  "(.obj .ply .off .stl .gltf .glb); says what is wrong otherwise (exit 4).");
        sub_->add_option("input", input_, "Input mesh file")->required();
        sub_->add_option("--density", density_, "Density in kg per model unit^3")
            ->check(CLI::PositiveNumber)
            ->default_val(density_);
        sub_->add_flag("--json", json_, "Print the result as JSON");
        sub_->add_flag("-q,--quiet", reporter_.quiet, "No warnings on stderr");
        sub_->add_option("--allow-path", load_.allowed_dirs, "Also let glTF buffer URIs resolve into this folder");
    }

    bool chosen() const override { return sub_->parsed(); }

    int run() override {
        auto mesh = loadPlainMesh(input_, load_);
        if (!mesh) return reporter_.fail(mesh.error());
        for (const Warning& w : mesh->warnings)  // e.g. faces-skipped: what the reader left out is never silent
            reporter_.warning(w.message);
        // The mesh's arrays move into the analysis (a big STL is not copied); only `topology` is used below.
        const MeshTopology topology =
            analyzeMeshTopology(std::move(mesh->vertices), std::move(mesh->triangles), mesh->vertices_distinct);
        if (!topology.closed()) {
            return reporter_.fail(makeError(
                ErrorKind::Processing, input_, "",
                "the mesh is not a closed, consistently oriented surface: " + std::to_string(topology.boundary_edges) +
                    " boundary edges, " + std::to_string(topology.non_manifold_edges) + " non-manifold edges, " +
                    std::to_string(topology.inconsistent_edges) + " inconsistently wound edges (after welding " +
                    std::to_string(topology.input_vertices) + " vertices to " +
                    std::to_string(topology.welded_vertices) + ", " + std::to_string(topology.triangles) +
                    " triangles)",
                "not-closed"));
        }
        auto mass = computeMeshMass(topology.welded_positions, topology.welded_triangles, density_);
        if (!mass) {
            // Closed and consistent but with non-positive volume: the faces point inwards.
            return reporter_.fail(makeError(ErrorKind::Processing, input_, "",
                                            "the surface is closed but its faces are wound inwards or it encloses "
                                            "no volume (" +
                                                mass.error().what + ")",
                                            "inverted"));
        }
        if (json_) {
            Json out{{"file", input_},
                     {"closed", true},
                     {"vertices", topology.welded_vertices},
                     {"triangles", topology.triangles},
                     {"density", density_}};
            const Json mass_json = massJson(*mass);
            for (const auto& [key, value] : mass_json.items())
                out[key] = value;
            std::cout << out.dump(2) << "\n";
        } else {
            std::printf("%s: closed surface, %zu vertices (welded from %zu), %zu triangles\n", input_.c_str(),
                        topology.welded_vertices, topology.input_vertices, topology.triangles);
            printMass(*mass, density_);
        }
        return 0;
    }

private:
    CLI::App* sub_ = nullptr;
    std::string input_;
    double density_ = 1000;
    bool json_ = false;
    LoadOptions load_;
    Reporter reporter_;
};

class HullCommand final : public Command {
public:
    void registerOn(CLI::App& app) override {
        sub_ = app.add_subcommand("hull",
                                  "Convex hull of all vertices of a plain mesh or point set (.obj .ply .off .stl "
                                  ".gltf .glb), written as .obj, .ply, .off or .stl.");
        sub_->add_option("input", input_, "Input mesh file")->required();
        sub_->add_option("-o,--output", output_, "Output .obj, .ply, .off or .stl")->required();
        // The rows of `cook`'s hull options (cook/cook_options.h), with this command's shorter help.
        addCookOption(*sub_, "--hull", settings_, choices_, "full, simplified or planes (see 'proxycook cook --help')");
        addCookOption(*sub_, "--max-vertices", settings_, choices_);
        addCookOption(*sub_, "--max-planes", settings_, choices_);
        addCookOption(*sub_, "--tolerance", settings_, choices_, "Relative stop tolerance");
        sub_->add_flag("--json", json_, "Print the hull's counts and mass properties as JSON");
        sub_->add_option("--density", density_, "Density for the printed mass, kg per unit^3")
            ->check(CLI::PositiveNumber)
            ->default_val(density_);
        sub_->add_flag("-q,--quiet", reporter_.quiet, "No warnings on stderr");
        sub_->add_option("--allow-path", load_.allowed_dirs, "Also let glTF buffer URIs resolve into this folder");
    }

    bool chosen() const override { return sub_->parsed(); }

    int run() override {
        applyChoices(choices_, settings_);
        const HullSettings& hull_settings = settings_.hull;
        const std::string extension = fs::path(output_).extension().string();
        auto mesh = loadPlainMesh(input_, load_);
        if (!mesh) return reporter_.fail(mesh.error());
        std::vector<Warning> warnings;
        // The report's containment is what cook records for the same points (buildHull's check tolerance, against
        // the hull as written), so `hull` and `cook` never disagree on pointsOutside.
        HullReport report;
        auto hull = buildHull(mesh->vertices, hull_settings, warnings, report);
        if (!hull) {
            Error error = hull.error();
            error.file = input_;
            return reporter_.fail(error);
        }
        auto bytes = renderHullMesh(*hull, extension);
        if (!bytes) {
            Error error = bytes.error();
            error.file = output_;
            return reporter_.fail(error);
        }
        auto written = writeFileAtomically(output_, *bytes);
        if (!written) return reporter_.fail(written.error());
        for (const Warning& w : mesh->warnings)
            reporter_.warning(w.message);
        for (const Warning& w : warnings)
            reporter_.warning(input_ + ": " + w.message);
        auto mass = computeHullMass(*hull, density_);
        const HullContainment& containment = report.containment;
        if (json_) {
            Json out{{"file", input_},
                     {"output", output_},
                     {"points", mesh->vertices.size()},
                     {"hullVertices", hull->vertices.size()},
                     {"hullFaces", hull->faces.size()},
                     {"pointsOutside", containment.points_outside},
                     {"maxOutsideDistance", containment.max_outside_distance},
                     {"checkTolerance", report.check_tolerance}};
            if (mass) out["mass"] = massJson(*mass);
            std::cout << out.dump(2) << "\n";
        } else {
            std::printf("%s: %zu points -> %zu hull vertices, %zu faces, volume %.9g, %d points outside (max %.3g)\n",
                        output_.c_str(), mesh->vertices.size(), hull->vertices.size(), hull->faces.size(),
                        mass ? mass->volume : 0.0, containment.points_outside, containment.max_outside_distance);
        }
        return 0;
    }

private:
    CLI::App* sub_ = nullptr;
    std::string input_;
    std::string output_;
    std::map<std::string, std::string> choices_;  // --hull's name (cook_option_cli.h)
    CookSettings settings_;                       // only .hull is used
    double density_ = 1000;
    bool json_ = false;
    LoadOptions load_;
    Reporter reporter_;
};

}  // namespace

std::unique_ptr<Command> makeMassCommand() { return std::make_unique<MassCommand>(); }
std::unique_ptr<Command> makeHullCommand() { return std::make_unique<HullCommand>(); }

}  // namespace proxycook::cli
