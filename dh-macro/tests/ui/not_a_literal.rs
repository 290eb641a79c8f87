dh_macro::robot!(robots / kr5_arc);

fn main() {}
