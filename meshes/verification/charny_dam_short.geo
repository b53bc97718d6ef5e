// Short rectangular dam on an impervious base (Charny): L = 10 m long, 11 m high, upstream water
// level h1 = 10 m, downstream h2 = 2 m. Structured 0.5 m quadrilaterals (20 x 22 cells); at L / h1 = 1 a seepage face about a metre high forms above the tailwater.
// Groups: dam; upstream (x = 0, y <= h1), upstream_dry (x = 0, y > h1), downstream (x = L,
// y <= h2), face (x = L, y > h2: the possible seepage face), base, crest.
L = 10; H = 11; h1 = 10; h2 = 2;
Point(1) = {0, 0, 0};
Point(2) = {L, 0, 0};
Point(3) = {L, h2, 0};
Point(4) = {L, H, 0};
Point(5) = {0, H, 0};
Point(6) = {0, h1, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6};
Plane Surface(1) = {1};
Transfinite Curve {1, 4} = 21;
Transfinite Curve {2} = 5;
Transfinite Curve {3} = 19;
Transfinite Curve {5} = 3;
Transfinite Curve {6} = 21;
Transfinite Surface {1} = {1, 2, 4, 5};
Recombine Surface {1};
Physical Surface("dam") = {1};
Physical Curve("base") = {1};
Physical Curve("downstream") = {2};
Physical Curve("face") = {3};
Physical Curve("crest") = {4};
Physical Curve("upstream_dry") = {5};
Physical Curve("upstream") = {6};
