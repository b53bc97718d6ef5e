// Coal-ash pond raised by the upstream method (a cross-section through the outer dyke; x = 0
// lies in the pond). A 10 m starter dyke (crest 5 m wide, both faces 1V:2H) on a 10 m
// foundation layer; settled ash behind it to its crest; two 5 m upstream raises (crest 4 m,
// faces 1V:2H), each set on the crest of the one below and on the settled ash; ash to z = 18 m
// behind the second raise, pond water at z = 19 m. Dimensions and sources: README.md.
// Materials: foundation, starter_dyke, raise_dyke, ash. Curves: base, right, left_below_water
// (x = 0, under the pond level), surface_below_water (the pond bed and the wetted upstream face
// of the top raise: fixed head 19 m), surface_above_water (the rest of the ground surface).
lc = 2;
Point(1) = {0, -10, 0, lc};
Point(2) = {200, -10, 0, lc};
Point(3) = {200, 0, 0, lc};
Point(4) = {180, 0, 0, lc};   // starter dyke, downstream toe
Point(5) = {135, 0, 0, lc};   // starter dyke, upstream toe
Point(6) = {0, 0, 0, lc};
Point(7) = {160, 10, 0, lc};  // starter dyke crest, downstream edge = raise 1 downstream toe
Point(8) = {155, 10, 0, lc};  // starter dyke crest, upstream edge
Point(9) = {0, 10, 0, lc};
Point(10) = {136, 10, 0, lc}; // raise 1, upstream toe on the ash
Point(11) = {150, 15, 0, lc}; // raise 1 crest, downstream edge = raise 2 downstream toe
Point(12) = {146, 15, 0, lc}; // raise 1 crest, upstream edge
Point(13) = {0, 15, 0, lc};
Point(14) = {126, 15, 0, lc}; // raise 2, upstream toe on the ash
Point(15) = {140, 20, 0, lc}; // raise 2 crest, downstream edge
Point(16) = {136, 20, 0, lc}; // raise 2 crest, upstream edge
Point(17) = {132, 18, 0, lc}; // ash surface meets raise 2
Point(18) = {134, 19, 0, lc}; // pond level on raise 2
Point(19) = {0, 18, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 7};
Line(5) = {7, 8};
Line(6) = {8, 5};
Line(7) = {5, 6};
Line(8) = {6, 1};
Line(9) = {5, 4};
Line(10) = {10, 8};
Line(11) = {9, 10};
Line(12) = {6, 9};
Line(13) = {7, 11};
Line(14) = {11, 12};
Line(15) = {12, 10};
Line(16) = {12, 14};
Line(17) = {14, 13};
Line(18) = {13, 9};
Line(19) = {11, 15};
Line(20) = {15, 16};
Line(21) = {16, 18};
Line(22) = {18, 17};
Line(23) = {17, 14};
Line(24) = {17, 19};
Line(25) = {19, 13};
Curve Loop(1) = {1, 2, 3, -9, 7, 8};           // foundation
Plane Surface(1) = {1};
Curve Loop(2) = {9, 4, 5, 6};                  // starter dyke
Plane Surface(2) = {2};
Curve Loop(3) = {-7, -6, -10, -11, -12};       // ash below z = 10
Plane Surface(3) = {3};
Curve Loop(4) = {10, -5, 13, 14, 15};          // raise 1
Plane Surface(4) = {4};
Curve Loop(5) = {11, -15, 16, 17, 18};         // ash, z = 10 to 15
Plane Surface(5) = {5};
Curve Loop(6) = {-16, -14, 19, 20, 21, 22, 23}; // raise 2
Plane Surface(6) = {6};
Curve Loop(7) = {-17, -23, 24, 25};            // ash, z = 15 to 18
Plane Surface(7) = {7};
Recombine Surface {1, 2, 3, 4, 5, 6, 7};
Physical Surface("foundation") = {1};
Physical Surface("starter_dyke") = {2};
Physical Surface("raise_dyke") = {4, 6};
Physical Surface("ash") = {3, 5, 7};
Physical Curve("base") = {1};
Physical Curve("right") = {2};
Physical Curve("left_below_water") = {8, 12, 18, 25};
Physical Curve("surface_below_water") = {24, 22};
Physical Curve("surface_above_water") = {3, 4, 13, 19, 20, 21};
