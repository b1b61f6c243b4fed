mod couette;
mod factorisation;
mod mixer;
mod poiseuille;
mod transient;
