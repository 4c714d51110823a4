// The cook option table (cook/cook_options.h) against schemas/cook-config.schema.json: every config key of the table
// is in the schema (top level, and under joints' additionalProperties) with the same type, range and enum names, and
// every schema property is in the table. A change to one side only fails here.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cook/cook_options.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

using Json = nlohmann::json;

Json loadSchema() { return Json::parse(test::readFile(test::sourceDir() / "schemas" / "cook-config.schema.json")); }

// Follows "$ref": "#/$defs/NAME" (the only form the schema uses).
const Json& resolve(const Json& schema, const Json& property) {
    if (property.is_object() && property.contains("$ref")) {
        const std::string ref = property["$ref"].get<std::string>();
        const std::string prefix = "#/$defs/";
        if (ref.rfind(prefix, 0) == 0) return schema["$defs"][ref.substr(prefix.size())];
    }
    return property;
}

// Appends to `problems` where `property` (resolved) and `row` disagree.
void compareBounds(const Json& p, double min, double max, bool exclusive, bool has_max, const std::string& where,
                   std::vector<std::string>& problems) {
    const char* min_key = exclusive ? "exclusiveMinimum" : "minimum";
    const char* other_min_key = exclusive ? "minimum" : "exclusiveMinimum";
    if (!p.contains(min_key) || p[min_key].get<double>() != min)
        problems.push_back(where + ": " + min_key + " should be " + std::to_string(min));
    if (p.contains(other_min_key)) problems.push_back(where + ": unexpected " + other_min_key);
    if (has_max && (!p.contains("maximum") || p["maximum"].get<double>() != max))
        problems.push_back(where + ": maximum should be " + std::to_string(max));
    if (!has_max && p.contains("maximum")) problems.push_back(where + ": the table has no maximum");
}

void compareRow(const Json& schema, const Json& property, const CookOption& row, const std::string& where,
                std::vector<std::string>& problems) {
    const Json& p = resolve(schema, property);
    auto expect_type = [&](const char* type) {
        if (p.value("type", "") != type) problems.push_back(where + ": type should be " + type);
    };
    switch (row.kind) {
        case OptionKind::Int:
            expect_type("integer");
            compareBounds(p, row.min, row.max, row.min_exclusive, row.has_max, where, problems);
            break;
        case OptionKind::Number:
            expect_type("number");
            compareBounds(p, row.min, row.max, row.min_exclusive, row.has_max, where, problems);
            break;
        case OptionKind::Enum: {
            std::vector<std::string> names;
            for (const auto& [name, value] : row.choices)
                names.emplace_back(name);
            if (!p.contains("enum") || p["enum"].get<std::vector<std::string>>() != names)
                problems.push_back(where + ": enum should be " + row.choiceList());
            break;
        }
        case OptionKind::String:
        case OptionKind::Regex:
            expect_type("string");
            break;
        case OptionKind::Bool:
            expect_type("boolean");
            break;
        case OptionKind::Range:
            expect_type("array");
            if (p.value("minItems", 0) != 2 || p.value("maxItems", 0) != 2)
                problems.push_back(where + ": should hold exactly 2 items");
            if (!p.contains("items") || p["items"].value("type", "") != "number") {
                problems.push_back(where + ": items should be numbers");
            } else {
                compareBounds(p["items"], row.min, row.max, row.min_exclusive, row.has_max, where + "/items", problems);
            }
            break;
    }
}

// Every disagreement between the table and `schema`, as readable lines; empty when they agree.
std::vector<std::string> tableVersusSchema(const Json& schema) {
    std::vector<std::string> problems;
    const Json& top = schema["properties"];
    const Json& joint = resolve(schema, top["joints"]["additionalProperties"])["properties"];
    for (const CookOption& row : cookOptions()) {
        if (row.key) {
            if (!top.contains(row.key))
                problems.push_back(std::string("/properties/") + row.key + ": missing from the schema");
            else
                compareRow(schema, top[row.key], row, std::string("/properties/") + row.key, problems);
        }
        if (row.joint_key) {
            const std::string where = std::string("joints/") + row.joint_key;
            if (!joint.contains(row.joint_key))
                problems.push_back(where + ": missing from the schema");
            else
                compareRow(schema, joint[row.joint_key], row, where, problems);
        }
    }
    for (const auto& [key, value] : top.items()) {
        if (key == "$schema" || key == "joints") continue;
        if (!optionByKey(key)) problems.push_back("/properties/" + key + ": not in the option table");
    }
    for (const auto& [key, value] : joint.items())
        if (!optionByJointKey(key)) problems.push_back("joints/" + key + ": not in the option table");
    return problems;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& line : lines)
        out += line + "\n";
    return out;
}

TEST(OptionTable, AgreesWithTheConfigSchema) {
    const std::vector<std::string> problems = tableVersusSchema(loadSchema());
    EXPECT_TRUE(problems.empty()) << joined(problems);
}

// The comparison must be able to fail: a range, an enum, a type and a key changed on the schema side only.
TEST(OptionTable, TheComparisonSeesAOneSidedChange) {
    const Json schema = loadSchema();
    Json changed = schema;
    changed["$defs"]["maxVertices"]["maximum"] = 99999;
    EXPECT_FALSE(tableVersusSchema(changed).empty());
    changed = schema;
    changed["properties"]["engine"]["enum"].push_back("havok");
    EXPECT_FALSE(tableVersusSchema(changed).empty());
    changed = schema;
    changed["properties"]["weightThreshold"].erase("exclusiveMinimum");
    changed["properties"]["weightThreshold"]["minimum"] = 0;
    EXPECT_FALSE(tableVersusSchema(changed).empty());
    changed = schema;
    changed["properties"]["minPoints"]["type"] = "number";
    EXPECT_FALSE(tableVersusSchema(changed).empty());
    changed = schema;
    changed["$defs"]["jointOverride"]["properties"]["friction"] = Json{{"type", "number"}};
    EXPECT_FALSE(tableVersusSchema(changed).empty());
    changed = schema;
    changed["properties"].erase("flatThickness");
    EXPECT_FALSE(tableVersusSchema(changed).empty());
}

// Each flag, top-level key and per-joint key names one row; enum names and values are one-to-one.
TEST(OptionTable, NamesAreUnique) {
    const std::vector<CookOption>& rows = cookOptions();
    for (size_t i = 0; i < rows.size(); ++i) {
        const CookOption& row = rows[i];
        EXPECT_TRUE(row.flag || row.key || row.joint_key) << "row " << i;
        if (row.flag) {
            EXPECT_EQ(optionByFlag(row.flag), &row) << row.flag;
        }
        if (row.key) {
            EXPECT_EQ(optionByKey(row.key), &row) << row.key;
        }
        if (row.joint_key) {
            EXPECT_EQ(optionByJointKey(row.joint_key), &row) << row.joint_key;
        }
        if (row.kind != OptionKind::Enum) continue;
        ASSERT_NE(row.default_text, nullptr) << row.flag;
        int value = -1;
        EXPECT_TRUE(row.choiceValue(row.default_text, value)) << row.flag;
        for (const auto& [name, v] : row.choices) {
            EXPECT_TRUE(row.choiceValue(name, value));
            EXPECT_EQ(value, v) << name;
            EXPECT_STREQ(row.choiceName(v), name);
        }
    }
    EXPECT_STREQ(optionChoiceName("engine", static_cast<int>(Engine::PhysXGpu)), "physx-gpu");
    EXPECT_STREQ(optionChoiceName("swingLimits", static_cast<int>(SwingLimitKind::Cone)), "cone");
}

// The stages' own names (hull/hull.h hullModeName, used in hull messages; cook/shape_mode.h shapeModeName, used in
// shape warnings) cannot read the table (the hull stage sits below cook): they must spell every value as it does.
TEST(OptionTable, StageNamesMatchTheTable) {
    const CookOption* hull = optionByKey("hull");
    const CookOption* shape = optionByKey("shape");
    ASSERT_TRUE(hull && shape);
    EXPECT_EQ(hull->choices.size(), 3u);
    for (const auto& [name, value] : hull->choices)
        EXPECT_STREQ(hullModeName(static_cast<HullMode>(value)), name);
    EXPECT_EQ(shape->choices.size(), 6u);
    for (const auto& [name, value] : shape->choices) {
        EXPECT_STREQ(shapeModeName(static_cast<ShapeMode>(value)), name);
        EXPECT_EQ(parseShapeMode(name), static_cast<ShapeMode>(value));
    }
}

// A per-joint value of a per-body row (one with both a top-level and a per-joint key) reaches exactly the field the
// command line sets, for the joints its glob matches and no other; per-joint-only rows have their own field.
TEST(OptionTable, PerJointBodySettingsReachTheCommandLinesField) {
    int body_rows = 0;
    for (const CookOption& row : cookOptions()) {
        if (!row.joint_key) continue;
        if (!row.key) {
            EXPECT_NE(row.set_joint, nullptr) << row.joint_key;
            continue;
        }
        EXPECT_EQ(row.set_joint, nullptr) << row.joint_key << ": a second field would mirror the command line's";
        ++body_rows;
        OptionValue value;
        value.choice = row.choices.empty() ? 0 : row.choices.back().second;
        value.integer = static_cast<int64_t>(row.max);
        value.number = row.max;
        CookSettings settings;
        JointOverride o;
        o.pattern = "arm*";
        OptionValue first = value;
        first.choice = row.choices.empty() ? 0 : row.choices.front().second;
        first.integer = static_cast<int64_t>(row.min);
        first.number = row.min;
        o.setBodySetting(row, first);
        o.setBodySetting(row, value);  // a repeated key: the last value wins
        ASSERT_EQ(o.body_settings.size(), 1u);
        settings.joint_overrides.push_back(o);
        CookSettings expected = settings;
        row.apply(value, expected);
        const HullSettings arm = hullSettingsForJoint(settings, "armL");
        const HullSettings leg = hullSettingsForJoint(settings, "legL");
        EXPECT_EQ(arm.mode, expected.hull.mode) << row.joint_key;
        EXPECT_EQ(arm.max_vertices, expected.hull.max_vertices) << row.joint_key;
        EXPECT_EQ(arm.max_planes, expected.hull.max_planes) << row.joint_key;
        EXPECT_EQ(arm.tolerance, expected.hull.tolerance) << row.joint_key;
        EXPECT_EQ(shapeModeForJoint(settings, "armL"), expected.shape) << row.joint_key;
        EXPECT_EQ(leg.mode, settings.hull.mode) << row.joint_key;
        EXPECT_EQ(leg.max_vertices, settings.hull.max_vertices) << row.joint_key;
        EXPECT_EQ(leg.max_planes, settings.hull.max_planes) << row.joint_key;
        EXPECT_EQ(leg.tolerance, settings.hull.tolerance) << row.joint_key;
        EXPECT_EQ(shapeModeForJoint(settings, "legL"), settings.shape) << row.joint_key;
        // The value differs from the default, so the comparison above sees whether it arrived.
        const bool changed = expected.hull.mode != settings.hull.mode ||
                             expected.hull.max_vertices != settings.hull.max_vertices ||
                             expected.hull.max_planes != settings.hull.max_planes ||
                             expected.hull.tolerance != settings.hull.tolerance || expected.shape != settings.shape;
        EXPECT_TRUE(changed) << row.joint_key;
    }
    EXPECT_EQ(body_rows, 5);  // hull, shape, maxVertices, maxPlanes, tolerance
}

}  // namespace
}  // namespace proxycook
