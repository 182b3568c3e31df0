//! The drive and coast flanks (geometry::flank): opposite tooth sides on each member.

use geometry::Flank;

#[test]
fn the_two_flanks_are_opposite_sides_and_round_trip() {
    for f in [Flank::Drive, Flank::Coast] {
        assert_eq!(Flank::of_face_gear_side(f.face_gear_side()), f);
    }
    assert_ne!(Flank::Drive.face_gear_side(), Flank::Coast.face_gear_side());
    assert_ne!(
        Flank::Drive.spur_pinion_side(),
        Flank::Coast.spur_pinion_side()
    );
}
