// A student's diffuse term, assigned only where the surface faces the light.
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

void main()
{
    vec3 N = normalize( normal_vector );
    vec3 L = normalize( light_position - point_position.xyz );
    float dd = dot( N, L );
    vec3 diffuse;
    vec3 partly;
    partly.x = dd;
    if ( dd > 0.0 ) {
        diffuse = vec3( dd );
    }
    gl_FragColor = vec4( diffuse, 1.0 );
}
