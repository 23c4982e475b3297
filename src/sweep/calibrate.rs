//! Writing corrected limits back into the URDF text.
