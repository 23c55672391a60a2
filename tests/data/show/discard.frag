varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

void main()
{
    vec3 N = normalize( normal_vector );
    vec3 L = normalize( light_position - point_position.xyz );
    float dd = dot( N, L );
    if ( dd < 0.0 ) discard;
    gl_FragColor = vec4( vec3( dd ), 1.0 );
}
