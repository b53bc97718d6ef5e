// Earth dam with a central clay core, after the Lower San Fernando Dam (California): 43 m high,
// crest 6 m wide, upstream slope 2.5H:1V, downstream 2H:1V, hydraulic-fill shells around a
// clay core (top 6 m wide at z = 38 m, sides 0.5H:1V, so 44 m wide at its base), on 12 m of
// alluvium; reservoir at z = 32 m (11 m below the crest). Dimensions and sources: README.md.
// Materials: upstream_shell, downstream_shell (the hydraulic fill on either side of the dam
// axis, split by a line from the core's top to the crest), core, foundation. Curves: base, left_below_water (x = 0, under the
// reservoir), right, upstream_below_water (reservoir bed and upstream face below the reservoir
// level: the fixed head of a seepage scene), upstream_above_water, crest, downstream (the
// downstream face: a seepage face), downstream_ground.
lc = 2.5;
H = 43; crest = 6; up = 2.5; down = 2.0; x_toe = 60; reservoir = 32; alluvium = 12;
core_top = 38; core_side = 0.5;
x_uc = x_toe + up * H;        // upstream crest edge, 167.5
x_dc = x_uc + crest;          // downstream crest edge, 173.5
x_dt = x_dc + down * H;       // downstream toe, 259.5
x_mid = 0.5 * (x_uc + x_dc);  // dam axis, 170.5
Point(1) = {0, -alluvium, 0, lc};
Point(2) = {320, -alluvium, 0, lc};
Point(3) = {320, 0, 0, lc};
Point(4) = {x_dt, 0, 0, lc};
Point(5) = {x_mid + 0.5 * crest + core_side * core_top, 0, 0, lc};  // core, downstream base
Point(6) = {x_mid - 0.5 * crest - core_side * core_top, 0, 0, lc};  // core, upstream base
Point(7) = {x_toe, 0, 0, lc};
Point(8) = {0, 0, 0, lc};
Point(9) = {x_toe + up * reservoir, reservoir, 0, lc};  // reservoir level on the upstream face
Point(10) = {x_uc, H, 0, lc};
Point(11) = {x_dc, H, 0, lc};
Point(12) = {x_mid + 0.5 * crest, core_top, 0, lc};
Point(13) = {x_mid - 0.5 * crest, core_top, 0, lc};
Point(14) = {x_mid, core_top, 0, lc};  // dam axis on the core's top
Point(15) = {x_mid, H, 0, lc};         // dam axis on the crest
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 1};
Line(9) = {7, 9};
Line(10) = {9, 10};
Line(11) = {10, 15};
Line(12) = {11, 4};
Line(13) = {6, 13};
Line(14) = {13, 14};
Line(15) = {12, 5};
Line(16) = {15, 11};
Line(17) = {14, 12};
Line(18) = {14, 15};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8};          // foundation alluvium
Plane Surface(1) = {1};
Curve Loop(2) = {-5, -15, -17, -14, -13};          // clay core
Plane Surface(2) = {2};
Curve Loop(3) = {-6, 13, 14, 18, -11, -10, -9};    // upstream shell
Plane Surface(3) = {3};
Curve Loop(4) = {17, 15, -4, -12, -16, -18};       // downstream shell
Plane Surface(4) = {4};
Recombine Surface {1, 2, 3, 4};
Physical Surface("foundation") = {1};
Physical Surface("core") = {2};
Physical Surface("upstream_shell") = {3};
Physical Surface("downstream_shell") = {4};
Physical Curve("base") = {1};
Physical Curve("right") = {2};
Physical Curve("downstream_ground") = {3};
Physical Curve("upstream_below_water") = {7, 9};
Physical Curve("left_below_water") = {8};
Physical Curve("upstream_above_water") = {10};
Physical Curve("crest") = {11, 16};
Physical Curve("downstream") = {12};
