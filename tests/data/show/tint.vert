// A tint assigned only on the right half of the mesh.
varying vec3 point_color;
varying vec4 point_position;
varying vec3 normal_vector;

void main()
{
    vec3 tint;
    if ( position.x > 0.0 ) tint = color;
    point_color = color;
    point_position = modelViewMatrix * vec4( position, 1.0 );
    normal_vector = normalMatrix * normal;
    gl_Position = projectionMatrix * point_position;
}
