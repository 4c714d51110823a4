// io: glTF 2.0 animations as plain data (keyframes decoded to double and validated), for the ragdoll stage that
// derives joint limits from the character's own motion.
//
// Nothing here is a tinygltf type; readAnimations (animation_read.cpp) is the one place that converts them, and it
// is meant to be called once from loadScene.
#pragma once

#include <string>
#include <vector>

#include "common/result.h"

namespace tinygltf {
class Model;
}

namespace proxycook {

struct DecodeBudget;  // io/gltf_precheck.h

enum class AnimationPath { Translation, Rotation, Scale, Weights };
enum class Interpolation { Step, Linear, CubicSpline };

// One channel of one animation: the keyframes of its sampler, already resolved.
//
// Layout: key-major. For key k, its value is values[k * components + c] (c < components). components is 3 for
// translation and scale, 4 for rotation (x, y, z, w as glTF writes quaternions), and the number of morph targets
// for weights. CUBICSPLINE channels also fill in_tangents and out_tangents in the same layout (the glTF tangents as
// stored: per second; the Hermite evaluation scales them by the key interval); STEP and LINEAR leave them empty.
//
// Guarantees of readAnimations: times non-empty, finite, times[0] >= 0, strictly increasing; values and tangents
// finite; rotation values (the spline vertices for CUBICSPLINE) normalised to unit length (they were non-zero and
// finite), with w >= 0 for STEP and LINEAR (same orientation; slerp re-picks the shortest path per interval) and
// their stored sign for CUBICSPLINE (tangents untouched); CUBICSPLINE has at least two keys. Units: seconds, model
// units, radians via quaternions.
struct AnimationChannel {
    int node = -1;  // target node index, valid in the model
    AnimationPath path = AnimationPath::Rotation;
    Interpolation interpolation = Interpolation::Linear;
    int sampler = -1;           // index into the glTF animation's samplers (for messages)
    int components = 0;         // see above
    std::vector<double> times;  // seconds
    std::vector<double> values;
    std::vector<double> in_tangents;   // CUBICSPLINE only
    std::vector<double> out_tangents;  // CUBICSPLINE only
};

struct Animation {
    std::string name;                        // may be empty
    int index = -1;                          // glTF animation index
    std::vector<AnimationChannel> channels;  // in the file's channel order (skipped channels left out)
};

// Reads every animation of `model`. `file` names the input for Error::file; accessors are decoded with
// decodeAccessor against `budget` (the loader's DecodeBudget); `first_synthetic_view` as in AccessorContext.
//
// Errors (InvalidInput, code "invalid-animation"; `where` names "animation A 'name' channel C" or "... sampler S"):
// sampler index out of range; unknown interpolation; input accessor not SCALAR FLOAT, empty, with non-finite or
// negative first time, or not strictly increasing; output accessor of the wrong type for the path (translation and
// scale VEC3 FLOAT; rotation VEC4 FLOAT or normalized BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT; weights SCALAR FLOAT
// or one of those normalized integers); an integer component type without `normalized`; output count not equal to
// the input count (x3 for CUBICSPLINE; x morph targets for weights); CUBICSPLINE with fewer than two keys;
// non-finite values; a zero-length rotation; target node out of range; weights on a node without a mesh with morph
// targets; two channels of one animation on the same node and path. Decoding failures of decodeAccessor (bounds,
// the decode budget) pass through unchanged.
// Skipped with one "animation-channel-skipped" warning each (not an error, glTF allows them): a channel without a
// target node (an extension such as KHR_animation_pointer targets something else) and a path this tool does not
// know (an extension's).
Result<std::vector<Animation>> readAnimations(const tinygltf::Model& model, const std::string& file,
                                              DecodeBudget& budget, int first_synthetic_view,
                                              std::vector<Warning>& warnings);

}  // namespace proxycook
